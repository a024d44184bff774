#pragma once
/// NatNet frame-of-data codec (OptiTrack Motive's streaming protocol), written from
/// the public NatNet SDK documentation and open-source format descriptions (the layout
/// is written out below; the emitter's settings: docs/simulator.md). One bitstream version is supported: NatNet 3.1 (also 3.0, same
/// frame layout). All fields little-endian, packed, no padding:
///
///   header:   u16 message id (NAT_FRAMEOFDATA = 7), u16 payload byte count
///   payload:  i32 frame number
///             i32 nMarkerSets { cstring name, i32 n, n x f32[3] }
///             i32 nOtherMarkers, n x f32[3]                     (legacy unlabeled)
///             i32 nRigidBodies { i32 id, f32 x y z, f32 qx qy qz qw,
///                                f32 mean error, i16 params (bit 0: tracking valid) }
///             i32 nSkeletons { i32 id, i32 nRigidBodies, rigid bodies as above }
///             i32 nLabeledMarkers { i32 id, f32 x y z, f32 size, i16 params, f32 residual }
///             i32 nForcePlates { i32 id, i32 nChannels { i32 nFrames, nFrames x f32 } }
///             i32 nDevices     { same as force plates }
///             u32 timecode, u32 timecode sub-frame, f64 timestamp (s)
///             u64 camera mid-exposure, u64 camera data received, u64 transmit (ticks)
///             i16 params (bit 0: recording, bit 1: tracked models changed)
///             i32 end-of-data tag (0)
/// Positions are metres in Motive's frame (Y up by default; see UpAxis), quaternions
/// (qx, qy, qz, qw) the rigid body's attitude in that frame.
///
/// The decoder is bounds-checked: every read checks the remaining length, every
/// count is checked against the bytes left before anything is allocated, and a
/// malformed packet is rejected with a reason; it never reads outside the buffer.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace antiswing::natnet {

inline constexpr std::uint16_t kNatFrameOfData = 7;   ///< NAT_FRAMEOFDATA message id
inline constexpr std::size_t kHeaderBytes = 4;
inline constexpr std::size_t kMaxPacketBytes = kHeaderBytes + 65535;
inline constexpr std::uint16_t kRigidBodyTrackingValid = 0x01;  ///< RigidBody::params bit
inline constexpr std::uint16_t kFrameRecording = 0x01;          ///< FrameOfData::params bit
inline constexpr std::uint16_t kFrameModelsChanged = 0x02;      ///< FrameOfData::params bit

using Vec3f = std::array<float, 3>;

struct MarkerSet {
  std::string name;
  std::vector<Vec3f> markers;  ///< m
  bool operator==(const MarkerSet&) const = default;
};

struct RigidBody {
  std::int32_t id = 0;
  Vec3f position{0.0f, 0.0f, 0.0f};                  ///< m, Motive frame
  std::array<float, 4> orientation{0.0f, 0.0f, 0.0f, 1.0f};  ///< qx, qy, qz, qw, Motive frame
  float mean_error = 0.0f;                            ///< mean marker residual, m
  std::uint16_t params = kRigidBodyTrackingValid;
  bool tracking_valid() const { return (params & kRigidBodyTrackingValid) != 0; }
  bool operator==(const RigidBody&) const = default;
};

struct Skeleton {
  std::int32_t id = 0;
  std::vector<RigidBody> bones;
  bool operator==(const Skeleton&) const = default;
};

struct LabeledMarker {
  std::int32_t id = 0;  ///< (model id << 16) | marker id
  Vec3f position{0.0f, 0.0f, 0.0f};
  float size = 0.0f;      ///< m
  std::uint16_t params = 0;
  float residual = 0.0f;  ///< mm/ray
  bool operator==(const LabeledMarker&) const = default;
};

/// Force plates and analog devices share one layout: channels of sample frames.
struct AnalogDevice {
  std::int32_t id = 0;
  std::vector<std::vector<float>> channels;
  bool operator==(const AnalogDevice&) const = default;
};

struct FrameOfData {
  std::int32_t frame_number = 0;
  std::vector<MarkerSet> marker_sets;
  std::vector<Vec3f> other_markers;
  std::vector<RigidBody> rigid_bodies;
  std::vector<Skeleton> skeletons;
  std::vector<LabeledMarker> labeled_markers;
  std::vector<AnalogDevice> force_plates;
  std::vector<AnalogDevice> devices;
  std::uint32_t timecode = 0;
  std::uint32_t timecode_sub = 0;
  double timestamp = 0.0;                         ///< s since Motive started
  std::uint64_t camera_mid_exposure_ticks = 0;    ///< high-resolution clock ticks
  std::uint64_t camera_data_received_ticks = 0;
  std::uint64_t transmit_ticks = 0;
  std::uint16_t params = 0;
  bool operator==(const FrameOfData&) const = default;
};

/// Serialises a frame (header included). Returns an empty vector if the payload would
/// exceed the 65535-byte limit of the header's length field.
std::vector<std::uint8_t> encode_frame(const FrameOfData& frame);

/// Result of decode_frame: the frame, or why the packet was rejected.
struct DecodeResult {
  std::optional<FrameOfData> frame;
  std::string error;   ///< empty on success; names the field and the byte offset otherwise
  bool ok() const { return frame.has_value(); }
};

/// Parses one UDP datagram holding a NatNet 3.x frame of data. Rejects a wrong message
/// id, a length field that disagrees with the datagram, truncated or oversized
/// counts, trailing bytes, non-terminated strings and a non-zero end-of-data tag.
DecodeResult decode_frame(std::span<const std::uint8_t> datagram);

/// Motive's up axis in the streamed data. Motive's default is Y up (right-handed,
/// floor plane X-Z); the "Z up" streaming option sends Z up directly.
enum class UpAxis { kY, kZ };

/// Motive frame -> project world frame W (X forward, Y left, Z up). With Y up the
/// room calibration's Z axis is taken as forward: (x_W, y_W, z_W) = (z_M, x_M, y_M),
/// a proper rotation (cyclic permutation); quaternions are re-expressed with the same
/// rotation (the rigid body's local axes are assumed created in the same convention).
Eigen::Vector3d position_to_world(const Vec3f& p_M, UpAxis up);
Eigen::Quaterniond orientation_to_world(const std::array<float, 4>& q_M, UpAxis up);
/// World -> Motive frame (what the simulator's emitter sends).
Vec3f position_from_world(const Eigen::Vector3d& p_W, UpAxis up);
std::array<float, 4> orientation_from_world(const Eigen::Quaterniond& q_W, UpAxis up);

}  // namespace antiswing::natnet
