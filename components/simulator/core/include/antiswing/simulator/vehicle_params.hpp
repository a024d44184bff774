#pragma once
/// The simulator's names for the vehicle file's schema, which lives in components/common/vehicle
/// (antiswing::vehicle, shared with the mixer and the tools).
#include "antiswing/vehicle/vehicle_params.hpp"

namespace antiswing::sim {

using vehicle::hover_rotor_speeds;
using vehicle::VehicleParams;

}  // namespace antiswing::sim
