#pragma once
/// The mocap bridge's core (docs/mocap_bridge.md): NatNet datagrams and command answers in,
/// poses of one rigid body in the project's world frame W and a diagnosed state out. No
/// socket, no clock: every call takes the time (ns, the node's clock).
///
/// Per data datagram (on_data): oversized/truncated -> decode error; NAT_MODELDEF -> model
/// definitions; NAT_FRAMEOFDATA decoded in the bitstream version (config, else the server's
/// NAT_SERVERINFO; unknown -> decode error); a frame number not above the last one is
/// out-of-order and dropped (unless the stream was stale: a server restart); a gap counts
/// the missed frames; the body (by name through the model definitions, or by id) is picked,
/// converted from Motive's frame (UpAxis) to W (natnet::position_to_world), checked finite
/// with a unit quaternion (|q| in [0.9, 1.1], then normalised), and stamped
///   latency_s = (transmit_ticks - camera_mid_exposure_ticks) / clock_frequency_hz
///   t_sample  = t_rx - latency_s          (camera exposure, in the node's clock)
/// (latency 0 when the server gave no clock frequency or the stamps are inconsistent or
/// above max_latency_s).
///
/// update(t) decides the State and a diagnosis naming the likely cause (see State). Single
/// untracked frames (short occlusions) are counted and published flagged, the state stays
/// STREAMING; TRACKING_LOST after stale_timeout_s without a tracked frame.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "antiswing/natnet/natnet.hpp"

namespace antiswing::mocap {

/// Same values as antiswing::msg::MOCAP_*.
enum class State : std::uint8_t {
  kConnecting = 0,    ///< NAT_CONNECT sent, no answer yet
  kNoServer = 1,      ///< no answer within connect_timeout_s
  kNoFrames = 2,      ///< the server answered, no frame of data within frame_timeout_s
  kNoBody = 3,        ///< frames decode, the configured body is not in them
  kDecodeErrors = 4,  ///< data datagrams arrive, none decodes
  kStreaming = 5,     ///< poses of the body
  kStale = 6,         ///< no frame for stale_timeout_s after frames had arrived
  kTrackingLost = 7,  ///< the body is in the frames but not tracked for stale_timeout_s (or never yet)
};
const char* state_name(State s);

struct CoreConfig {
  std::string body_name;     ///< non-empty: the body is chosen by name (model definitions)
  std::int32_t body_id = 1;  ///< used when body_name is empty
  natnet::UpAxis up = natnet::UpAxis::kY;
  bool multicast = false;  ///< the data channel the node listens on
  std::string multicast_group = "239.255.42.99";
  std::uint16_t data_port = 1511;
  std::string interface_address = "127.0.0.1";  ///< for the diagnoses
  std::optional<natnet::Version> version;       ///< forced bitstream version; nullopt: the server's
  double connect_timeout_s = 2.0;               ///< s without NAT_SERVERINFO -> kNoServer
  double frame_timeout_s = 2.0;  ///< s after the server answered without a frame -> kNoFrames / kDecodeErrors
  double stale_timeout_s = 0.1;  ///< s without a frame after frames -> kStale
  double max_latency_s = 0.5;    ///< larger stamp differences are not trusted, s
};

/// A pose of the configured body in W.
struct Pose {
  std::int64_t t_sample_ns = 0;  ///< camera exposure, node clock
  std::int32_t frame_number = 0;
  std::int32_t body_id = 0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();            ///< m
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< unit
  double mean_error = 0.0;                                   ///< m
  bool tracking_valid = false;
  double latency_s = 0.0;  ///< s
};

struct Counters {
  std::uint64_t datagrams = 0;      ///< data-channel datagrams
  std::uint64_t frames = 0;         ///< frames decoded
  std::uint64_t decode_errors = 0;  ///< malformed/truncated/oversized/undecodable, dropped
  std::uint64_t out_of_order = 0;   ///< dropped
  std::uint64_t frames_missed = 0;  ///< frame-number gaps
  std::uint64_t body_missing = 0;
  std::uint64_t untracked = 0;
  std::uint64_t rejected = 0;  ///< non-finite or non-unit poses, dropped
  std::uint64_t stale_episodes = 0;
  std::uint64_t poses = 0;           ///< poses returned by on_data
  std::uint64_t command_errors = 0;  ///< command-channel answers that did not decode
  std::uint64_t other_messages = 0;  ///< other NatNet messages, ignored
};

class BridgeCore {
 public:
  explicit BridgeCore(CoreConfig cfg);

  /// The node's first step: the connect timer starts.
  void start(std::int64_t t_ns);
  void on_server_info(const natnet::ServerInfo& info, std::int64_t t_ns);
  void on_model_definitions(const natnet::ModelDefinitions& defs, std::int64_t t_ns);
  /// A command-channel datagram: NAT_SERVERINFO, NAT_MODELDEF (others counted and ignored).
  void on_command(std::span<const std::uint8_t> datagram, std::int64_t t_ns);
  /// A data-channel datagram; a pose when it carried the configured body.
  std::optional<Pose> on_data(std::span<const std::uint8_t> datagram, bool truncated, std::int64_t t_rx_ns);
  /// Re-evaluates the state at time t_ns. Returns true if the state changed.
  bool update(std::int64_t t_ns);

  State state() const { return state_; }
  const std::string& diagnosis() const { return diagnosis_; }
  const Counters& counters() const { return counters_; }
  bool server_answered() const { return server_.has_value(); }
  const std::optional<natnet::ServerInfo>& server() const { return server_; }
  /// The version frames are decoded in (nullopt: not known yet).
  std::optional<natnet::Version> version() const;
  /// Id of the configured body (nullopt: by name and not resolved yet).
  std::optional<std::int32_t> body_id() const;
  /// True when the model definitions should be (re)requested: by name and unresolved, or
  /// the frames said the tracked models changed.
  bool want_model_definitions() const { return need_models_; }
  /// Last frame's age at t_ns, s (-1 if none).
  double frame_age_s(std::int64_t t_ns) const;
  double last_latency_s() const { return last_latency_s_; }

 private:
  std::string no_frames_cause() const;
  std::string no_body_cause() const;

  CoreConfig cfg_;
  std::optional<std::int64_t> start_ns_;
  std::optional<natnet::ServerInfo> server_;
  std::int64_t server_ns_ = 0;
  std::optional<natnet::ModelDefinitions> models_;
  std::optional<std::int32_t> resolved_id_;
  bool need_models_ = false;
  std::optional<std::int32_t> last_frame_number_;
  std::optional<std::int64_t> last_frame_ns_;
  std::optional<std::int64_t> last_error_ns_;
  std::string last_error_;
  std::vector<std::int32_t> last_ids_;  // rigid-body ids of the last frame (first 8)
  bool last_had_body_ = false;
  bool last_tracked_ = false;
  std::optional<std::int64_t> last_tracked_ns_;  // ns, last frame with the body tracked
  bool stale_ = false;
  double last_latency_s_ = 0.0;  // s
  State state_ = State::kConnecting;
  std::string diagnosis_ = "connecting";
  Counters counters_;
};

}  // namespace antiswing::mocap
