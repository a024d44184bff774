# antiswing::vehicle: the schema of config/vehicle/*.yaml (VehicleParams: masses, inertia,
# rotor geometry, rotor limits, drag, ESC curve) and what follows from it alone (hover rotor
# speeds). Read by the simulator, the mixer and the tools; no DDS. See docs/model.md.
add_library(antiswing_vehicle STATIC src/vehicle_params.cpp)
add_library(antiswing::vehicle ALIAS antiswing_vehicle)
target_include_directories(antiswing_vehicle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(antiswing_vehicle PUBLIC antiswing::math antiswing::config antiswing::pwm_curve)
antiswing_target_defaults(antiswing_vehicle)
