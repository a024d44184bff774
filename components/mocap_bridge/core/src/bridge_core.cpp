#include "antiswing/mocap_bridge/bridge_core.hpp"

#include <cmath>
#include <sstream>

namespace antiswing::mocap {

namespace nn = antiswing::natnet;

const char* state_name(State s) {
  switch (s) {
    case State::kConnecting: return "CONNECTING";
    case State::kNoServer: return "NO_SERVER";
    case State::kNoFrames: return "NO_FRAMES";
    case State::kNoBody: return "NO_BODY";
    case State::kDecodeErrors: return "DECODE_ERRORS";
    case State::kStreaming: return "STREAMING";
    case State::kStale: return "STALE";
    case State::kTrackingLost: return "TRACKING_LOST";
  }
  return "?";
}

namespace {
std::string group_str(const std::array<std::uint8_t, 4>& g) {
  return std::to_string(g[0]) + "." + std::to_string(g[1]) + "." + std::to_string(g[2]) + "." + std::to_string(g[3]);
}
std::int64_t ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
}  // namespace

BridgeCore::BridgeCore(CoreConfig cfg) : cfg_(std::move(cfg)) {
  need_models_ = !cfg_.body_name.empty();
  if (cfg_.body_name.empty()) resolved_id_ = cfg_.body_id;
}

void BridgeCore::start(std::int64_t t_ns) {
  if (!start_ns_) start_ns_ = t_ns;
}

std::optional<nn::Version> BridgeCore::version() const {
  if (cfg_.version) return cfg_.version;
  if (server_) return server_->version();
  return std::nullopt;
}

std::optional<std::int32_t> BridgeCore::body_id() const { return resolved_id_; }

double BridgeCore::frame_age_s(std::int64_t t_ns) const {
  return last_frame_ns_ ? static_cast<double>(t_ns - *last_frame_ns_) * 1e-9 : -1.0;
}

void BridgeCore::on_server_info(const nn::ServerInfo& info, std::int64_t t_ns) {
  if (!server_) server_ns_ = t_ns;
  server_ = info;
}

void BridgeCore::on_model_definitions(const nn::ModelDefinitions& defs, std::int64_t /*t_ns*/) {
  models_ = defs;
  need_models_ = false;
  if (!cfg_.body_name.empty()) {
    const auto* rb = defs.find(cfg_.body_name);
    if (rb != nullptr) {
      resolved_id_ = rb->id;
    } else {
      resolved_id_.reset();
    }
  }
}

void BridgeCore::on_command(std::span<const std::uint8_t> d, std::int64_t t_ns) {
  const auto id = nn::message_id(d);
  if (id == nn::kNatServerInfo) {
    const auto r = nn::decode_server_info(d);
    if (r.ok()) {
      on_server_info(*r.value, t_ns);
    } else {
      ++counters_.command_errors;
    }
  } else if (id == nn::kNatModelDef) {
    const auto v = version();
    const auto r = nn::decode_model_definitions(d, v ? *v : nn::kV41);
    if (r.ok()) {
      on_model_definitions(*r.value, t_ns);
    } else {
      ++counters_.command_errors;
      last_error_ = std::string("model definitions: ") + r.error;
    }
  } else if (!id) {
    ++counters_.command_errors;
  } else {
    ++counters_.other_messages;
  }
}

std::optional<Pose> BridgeCore::on_data(std::span<const std::uint8_t> d, bool truncated, std::int64_t t) {
  ++counters_.datagrams;
  const auto fail = [&](const std::string& why) {
    ++counters_.decode_errors;
    last_error_ = why;
    last_error_ns_ = t;
    return std::optional<Pose>{};
  };
  if (truncated || d.size() > nn::kMaxPacketBytes)
    return fail("datagram of " + std::to_string(d.size()) + "+ bytes is larger than any NatNet packet");
  const auto id = nn::message_id(d);
  if (id == nn::kNatModelDef) {  // Motive also multicasts the model definitions
    on_command(d, t);
    return std::nullopt;
  }
  if (id && *id != nn::kNatFrameOfData) {
    ++counters_.other_messages;
    return std::nullopt;
  }
  const auto v = version();
  if (!v) return fail("bitstream version unknown (no NAT_SERVERINFO and natnet_version auto)");
  const nn::DecodeResult r = nn::decode_frame(d, *v);
  if (!r.ok()) return fail(std::string(nn::error_name(r.code)) + ": " + r.error);
  const nn::FrameOfData& f = *r.frame;
  const bool was_stale = last_frame_ns_ && (t - *last_frame_ns_) > ns(cfg_.stale_timeout_s);
  if (last_frame_number_ && f.frame_number <= *last_frame_number_ && !was_stale) {
    ++counters_.out_of_order;
    return std::nullopt;
  }
  if (last_frame_number_ && f.frame_number > *last_frame_number_ && !was_stale)
    counters_.frames_missed += static_cast<std::uint64_t>(f.frame_number - *last_frame_number_ - 1);
  ++counters_.frames;
  last_frame_number_ = f.frame_number;
  last_frame_ns_ = t;
  if ((f.params & nn::kFrameModelsChanged) != 0) need_models_ = true;
  last_ids_.clear();
  for (const auto& rb : f.rigid_bodies)
    if (last_ids_.size() < 8) last_ids_.push_back(rb.id);
  const nn::RigidBody* body = nullptr;
  if (resolved_id_)
    for (const auto& rb : f.rigid_bodies)
      if (rb.id == *resolved_id_) body = &rb;
  last_had_body_ = body != nullptr;
  if (body == nullptr) {
    ++counters_.body_missing;
    return std::nullopt;
  }
  last_tracked_ = body->tracking_valid();
  if (last_tracked_) {
    last_tracked_ns_ = t;
  } else {
    ++counters_.untracked;
  }

  Pose p;
  p.frame_number = f.frame_number;
  p.body_id = body->id;
  p.tracking_valid = last_tracked_;
  p.p_WB = nn::position_to_world(body->position, cfg_.up);
  const Eigen::Quaterniond q = nn::orientation_to_world(body->orientation, cfg_.up);
  const double norm = q.norm();
  const bool finite = p.p_WB.allFinite() && q.coeffs().allFinite() && std::isfinite(body->mean_error);
  if (!finite || (last_tracked_ && (norm < 0.9 || norm > 1.1))) {
    ++counters_.rejected;
    return std::nullopt;
  }
  p.q_WB = norm > 0.0 ? q.normalized() : Eigen::Quaterniond::Identity();
  p.mean_error = body->mean_error;
  double latency = 0.0;
  if (server_ && server_->clock_frequency_hz > 0 && f.transmit_ticks >= f.camera_mid_exposure_ticks) {
    latency = static_cast<double>(f.transmit_ticks - f.camera_mid_exposure_ticks) /
              static_cast<double>(server_->clock_frequency_hz);
    if (latency > cfg_.max_latency_s) latency = 0.0;
  }
  last_latency_s_ = latency;
  p.latency_s = latency;
  p.t_sample_ns = t - ns(latency);
  ++counters_.poses;
  return p;
}

std::string BridgeCore::no_frames_cause() const {
  std::ostringstream o;
  const std::string listen = cfg_.multicast
                                 ? ("multicast group " + cfg_.multicast_group + ":" + std::to_string(cfg_.data_port) +
                                    " on " + cfg_.interface_address)
                                 : ("unicast " + cfg_.interface_address + ":" + std::to_string(cfg_.data_port));
  o << "server " << server_->application << " (NatNet " << server_->version().str() << ") answers but no frame of data"
    << " arrives on " << listen << ": ";
  if (!server_->has_connection_info) {
    o << "check unicast/multicast, group, data port and interface against the server's streaming settings";
    return o.str();
  }
  const std::string sgroup = group_str(server_->multicast_group);
  if (server_->multicast && !cfg_.multicast) {
    o << "unicast/multicast mismatch: the server streams multicast to " << sgroup << ":" << server_->data_port
      << " (set transport: multicast)";
  } else if (!server_->multicast && cfg_.multicast) {
    o << "unicast/multicast mismatch: the server streams unicast (set transport: unicast)";
  } else if (cfg_.multicast && sgroup != cfg_.multicast_group) {
    o << "wrong multicast group: the server streams to " << sgroup << ", the bridge joined " << cfg_.multicast_group;
  } else if (server_->data_port != cfg_.data_port) {
    o << "wrong data port: the server streams to port " << server_->data_port << ", the bridge listens on "
      << cfg_.data_port;
  } else if (cfg_.multicast) {
    o << "wrong interface (" << cfg_.interface_address
      << ") or multicast not delivered to this host (route, IGMP snooping, firewall); or streaming is off";
  } else {
    o << "streaming is off in the server, or a firewall drops the data port";
  }
  return o.str();
}

std::string BridgeCore::no_body_cause() const {
  std::ostringstream ids;
  for (std::size_t i = 0; i < last_ids_.size(); ++i) ids << (i ? ", " : "") << last_ids_[i];
  const std::string carried = last_ids_.empty() ? "no rigid body" : ("rigid bodies " + ids.str());
  std::ostringstream o;
  if (!cfg_.body_name.empty() && !models_) {
    o << "frames carry " << carried << "; waiting for the model definitions to find '" << cfg_.body_name
      << "' (the server does not answer NAT_REQUEST_MODELDEF)";
  } else if (!cfg_.body_name.empty() && !resolved_id_) {
    std::ostringstream names;
    for (std::size_t i = 0; i < models_->rigid_bodies.size() && i < 8; ++i)
      names << (i ? ", " : "") << "'" << models_->rigid_bodies[i].name << "'";
    o << "no rigid body named '" << cfg_.body_name << "' in the server's model definitions (it has "
      << (models_->rigid_bodies.empty() ? std::string("none") : names.str()) << "): renamed, or not created";
  } else if (!cfg_.body_name.empty()) {
    o << "rigid body '" << cfg_.body_name << "' (id " << *resolved_id_ << ") is defined but not streamed: frames carry "
      << carried << " (enable it in the streaming settings, or it is deactivated)";
  } else {
    o << "frames carry " << carried << " but not id " << cfg_.body_id
      << ": wrong rigid_body_id, body renumbered or not streamed";
  }
  return o.str();
}

bool BridgeCore::update(std::int64_t t) {
  const State old_state = state_;
  const std::int64_t t0 = start_ns_.value_or(t);
  const bool have_frames = last_frame_ns_.has_value();
  const double age = frame_age_s(t);
  if (have_frames && age > cfg_.stale_timeout_s) {
    if (!stale_) ++counters_.stale_episodes;
    stale_ = true;
    state_ = State::kStale;
    std::ostringstream o;
    o << "stream stale: no frame for " << age << " s (last frame " << last_frame_number_.value_or(0)
      << "): the server stopped streaming, or the network drops the data";
    diagnosis_ = o.str();
  } else if (have_frames) {
    stale_ = false;
    if (!last_had_body_) {
      state_ = State::kNoBody;
      diagnosis_ = no_body_cause();
    } else if (!last_tracked_ && (!last_tracked_ns_ || t - *last_tracked_ns_ > ns(cfg_.stale_timeout_s))) {
      state_ = State::kTrackingLost;
      diagnosis_ = "rigid body " + std::to_string(resolved_id_.value_or(-1)) +
                   " is streamed but not tracked (occluded, out of the volume, or too few markers)";
    } else {
      state_ = State::kStreaming;
      diagnosis_ = "streaming rigid body " + std::to_string(*resolved_id_) + " (NatNet " +
                   (version() ? version()->str() : std::string("?")) + ")";
    }
  } else if (counters_.decode_errors > 0 && (server_ || t - t0 > ns(cfg_.frame_timeout_s))) {
    state_ = State::kDecodeErrors;
    std::ostringstream o;
    o << counters_.decode_errors << " datagrams on the data channel did not decode (last: " << last_error_ << ")";
    if (version()) {
      o << ": version mismatch? decoding NatNet " << version()->str();
      if (server_) o << ", the server says " << server_->version().str();
      if (cfg_.version) o << " (natnet_version is forced in the config)";
    }
    diagnosis_ = o.str();
  } else if (server_ && t - server_ns_ > ns(cfg_.frame_timeout_s)) {
    state_ = State::kNoFrames;
    diagnosis_ = no_frames_cause();
  } else if (!server_ && t - t0 > ns(cfg_.connect_timeout_s)) {
    state_ = State::kNoServer;
    diagnosis_ = "no answer to NAT_CONNECT for " + std::to_string(static_cast<int>((t - t0) / 1'000'000'000)) +
                 " s: the server is not running, or wrong server_address / command_port, or a firewall";
  } else {
    state_ = State::kConnecting;
    diagnosis_ = server_ ? "server answered, waiting for frames" : "connecting";
  }
  return state_ != old_state;
}

}  // namespace antiswing::mocap
