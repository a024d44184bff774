#pragma once
/// NatNet codec (OptiTrack Motive's streaming protocol), written from the public NatNet SDK
/// documentation and open-source format descriptions (see docs/natnet.md for the layouts).
/// Shared by the simulator's emitter/server and the mocap bridge. Bytes in, a typed value
/// or a typed error out: no sockets, no clock.
///
/// Every message: u16 message id, u16 payload byte count, payload. All fields little-endian,
/// packed, no padding. Supported bitstream versions: 3.0, 3.1, 4.0, 4.1 (Version). Frame of
/// data (NAT_FRAMEOFDATA = 7), in this order:
///
///   i32 frame number
///   marker sets     { cstring name, i32 n, n x f32[3] }
///   other markers   f32[3] each (legacy unlabeled)
///   rigid bodies    { i32 id, f32 x y z, f32 qx qy qz qw, f32 mean error, i16 params }
///   skeletons       { i32 id, i32 nRigidBodies, rigid bodies as above }
///   assets          (4.1 only; skipped by their byte count, never parsed)
///   labeled markers { i32 id, f32 x y z, f32 size, i16 params, f32 residual }
///   force plates    { i32 id, i32 nChannels { i32 nFrames, nFrames x f32 } }
///   devices         { same as force plates }
///   u32 timecode, u32 timecode sub-frame, f64 timestamp (s)
///   u64 camera mid-exposure, u64 camera data received, u64 transmit (clock ticks)
///   u32 precision timestamp s, u32 precision timestamp fraction (4.1 only)
///   i16 params (bit 0: recording, bit 1: tracked models changed), i32 end-of-data tag (0)
///
/// Each section starts with an i32 element count; from 4.1 on it is followed by an i32 byte
/// count of the section's elements. 3.0, 3.1 and 4.0 have the same frame layout (4.0 differs
/// in the model definitions: marker names in rigid-body descriptions).
///
/// Versions newer than 4.1 (4.2 and up) are decoded in "forward" mode: each section whose
/// byte count disagrees with the 4.1 layout is skipped by that count (FrameOfData::
/// sections_skipped), bytes after the 4.1 suffix are ignored. Nothing is ever guessed.
///
/// Positions are metres in Motive's frame (Y up by default; see UpAxis), quaternions
/// (qx, qy, qz, qw) the rigid body's attitude in that frame.
///
/// The decoder is bounds-checked: every read checks the remaining length, every count is
/// checked against the bytes left before anything is allocated, and a malformed packet is
/// rejected with a typed Error and a reason naming the field and byte offset.
#include <array>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace antiswing::natnet {

// ---- message ids --------------------------------------------------------------------
inline constexpr std::uint16_t kNatConnect = 0;                ///< client -> server: hello
inline constexpr std::uint16_t kNatServerInfo = 1;             ///< server -> client: ServerInfo
inline constexpr std::uint16_t kNatRequest = 2;                ///< client -> server: text command
inline constexpr std::uint16_t kNatResponse = 3;               ///< server -> client: answer
inline constexpr std::uint16_t kNatRequestModelDef = 4;        ///< client -> server
inline constexpr std::uint16_t kNatModelDef = 5;               ///< server -> client: ModelDefinitions
inline constexpr std::uint16_t kNatRequestFrameOfData = 6;     ///< client -> server
inline constexpr std::uint16_t kNatFrameOfData = 7;            ///< server -> client(s): FrameOfData
inline constexpr std::uint16_t kNatMessageString = 8;          ///< server -> client: text
inline constexpr std::uint16_t kNatDisconnect = 9;             ///< client -> server
inline constexpr std::uint16_t kNatKeepAlive = 10;             ///< client -> server (unicast)
inline constexpr std::uint16_t kNatUnrecognizedRequest = 100;  ///< server -> client

inline constexpr std::size_t kHeaderBytes = 4;
inline constexpr std::size_t kMaxPacketBytes = kHeaderBytes + 65535;
inline constexpr std::size_t kNameBytes = 256;                  ///< fixed name field of connect / server info
inline constexpr std::uint16_t kRigidBodyTrackingValid = 0x01;  ///< RigidBody::params bit
inline constexpr std::uint16_t kFrameRecording = 0x01;          ///< FrameOfData::params bit
inline constexpr std::uint16_t kFrameModelsChanged = 0x02;      ///< FrameOfData::params bit

/// A NatNet bitstream version (major.minor; the build numbers do not change the layout).
struct Version {
  std::uint8_t major = 3;
  std::uint8_t minor = 1;
  bool operator==(const Version&) const = default;
  // Written out: clang-tidy 14 reports the literal 0 of a defaulted <=> as modernize-use-nullptr.
  std::strong_ordering operator<=>(const Version& o) const {
    return major != o.major ? major <=> o.major : minor <=> o.minor;
  }
  /// "4.1"
  std::string str() const;
};
inline constexpr Version kV30{3, 0};
inline constexpr Version kV31{3, 1};
inline constexpr Version kV40{4, 0};
inline constexpr Version kV41{4, 1};
/// The versions whose layout this codec knows exactly.
inline constexpr std::array kSupportedVersions{kV30, kV31, kV40, kV41};
/// True for 3.0, 3.1, 4.0, 4.1 and for 4.x newer than 4.1 (forward mode).
bool decodable(Version v);
/// Parses "3.0", "3.1", "4.0", "4.1" (any "M.m" with M, m in 0..255); nullopt otherwise.
std::optional<Version> parse_version(std::string_view s);

/// Why a datagram was rejected.
enum class Error : std::uint8_t {
  kNone = 0,
  kTruncatedHeader,     ///< fewer than 4 bytes
  kOversized,           ///< longer than the largest NatNet packet (kMaxPacketBytes)
  kWrongMessage,        ///< the message id is not the one asked to decode
  kLengthMismatch,      ///< the header's byte count is larger than the datagram
  kTrailingBytes,       ///< the datagram is longer than the header's byte count
  kTruncated,           ///< a field runs past the end of the payload (or of its section)
  kNegativeCount,       ///< an element count below 0
  kCountTooLarge,       ///< an element count that cannot fit in the bytes left
  kUnterminatedString,  ///< a C string without its NUL
  kSectionSize,         ///< a 4.1 section or dataset byte count that disagrees with its content
  kUnknownDataset,      ///< a model-definition type that cannot be skipped (no byte count before 4.1)
  kBadEndTag,           ///< the end-of-data tag is not 0
  kUnparsedBytes,       ///< bytes left after the last field
  kUnsupportedVersion,  ///< a version this codec does not decode
};
/// "truncated", "count_too_large", ...: stable names (logs, status, the corpus file names).
const char* error_name(Error e);

// ---- frame of data ------------------------------------------------------------------
using Vec3f = std::array<float, 3>;

struct MarkerSet {
  std::string name;
  std::vector<Vec3f> markers;  ///< m
  bool operator==(const MarkerSet&) const = default;
};

struct RigidBody {
  std::int32_t id = 0;
  Vec3f position{0.0f, 0.0f, 0.0f};                          ///< m, Motive frame
  std::array<float, 4> orientation{0.0f, 0.0f, 0.0f, 1.0f};  ///< qx, qy, qz, qw, Motive frame
  float mean_error = 0.0f;                                   ///< mean marker residual, m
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
  float size = 0.0f;  ///< m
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
  std::uint32_t assets_skipped = 0;  ///< 4.1 asset section: elements skipped by byte count (decode only)
  std::vector<LabeledMarker> labeled_markers;
  std::vector<AnalogDevice> force_plates;
  std::vector<AnalogDevice> devices;
  std::uint32_t timecode = 0;
  std::uint32_t timecode_sub = 0;
  double timestamp = 0.0;                       ///< s since Motive started
  std::uint64_t camera_mid_exposure_ticks = 0;  ///< high-resolution clock ticks
  std::uint64_t camera_data_received_ticks = 0;
  std::uint64_t transmit_ticks = 0;
  std::uint32_t precision_timestamp_s = 0;     ///< 4.1: PTP/eSync seconds
  std::uint32_t precision_timestamp_frac = 0;  ///< 4.1: fraction of a second (units of 2^-32 s)
  std::uint16_t params = 0;
  std::uint32_t sections_skipped = 0;  ///< forward mode: sections skipped by byte count (decode only)
  bool operator==(const FrameOfData&) const = default;
};

/// A decoded value or why the datagram was rejected.
template <class T>
struct Decoded {
  std::optional<T> value;
  Error code = Error::kNone;
  std::string error;  ///< empty on success; names the field and the byte offset otherwise
  bool ok() const { return value.has_value(); }
};

/// decode_frame's result (`frame` rather than `value`).
struct DecodeResult {
  std::optional<FrameOfData> frame;
  Error code = Error::kNone;
  std::string error;
  bool ok() const { return frame.has_value(); }
};

/// Serialises a frame in the layout of `version` (header included). Returns an empty
/// vector if the payload would exceed 65535 bytes or the version is not one of
/// kSupportedVersions. Assets are written as an empty section (4.1).
std::vector<std::uint8_t> encode_frame(const FrameOfData& frame, Version version = kV31);

/// Parses one datagram holding a frame of data of bitstream `version`. Rejects a wrong
/// message id, a length field that disagrees with the datagram, truncated or oversized
/// counts, 4.1 section byte counts that disagree with their content, trailing bytes,
/// non-terminated strings and a non-zero end-of-data tag.
DecodeResult decode_frame(std::span<const std::uint8_t> datagram, Version version = kV31);

// ---- command channel ----------------------------------------------------------------

/// The message id of a datagram (nullopt if shorter than the header).
std::optional<std::uint16_t> message_id(std::span<const std::uint8_t> datagram);

/// A message without payload (NAT_REQUEST_MODELDEF, NAT_KEEPALIVE, NAT_DISCONNECT, ...).
std::vector<std::uint8_t> encode_empty(std::uint16_t id);

/// NAT_CONNECT payload (the SDK's sender block): char name[256], u8 version[4],
/// u8 natnet_version[4] (the bitstream version the client asks for; 0.0 = the server's).
struct ConnectRequest {
  std::string client_name = "antiswing-mocap-bridge";
  std::array<std::uint8_t, 4> client_version{1, 0, 0, 0};
  std::array<std::uint8_t, 4> natnet_version{0, 0, 0, 0};
  bool operator==(const ConnectRequest&) const = default;
};
std::vector<std::uint8_t> encode_connect(const ConnectRequest& c);
/// Accepts an empty payload (older clients: all fields default) or >= 264 bytes.
Decoded<ConnectRequest> decode_connect(std::span<const std::uint8_t> datagram);

/// NAT_SERVERINFO payload: char application[256], u8 app_version[4], u8 natnet_version[4];
/// NatNet 3.0+ servers append u64 high-resolution clock frequency (ticks/s), u16 data port,
/// u8 is-multicast, u8 multicast group[4] (279 bytes in all).
struct ServerInfo {
  std::string application = "Motive";
  std::array<std::uint8_t, 4> app_version{3, 1, 0, 0};
  std::array<std::uint8_t, 4> natnet_version{4, 1, 0, 0};
  bool has_connection_info = true;       ///< the 3.0+ fields were present
  std::uint64_t clock_frequency_hz = 0;  ///< ticks per second of the frame timestamps
  std::uint16_t data_port = 1511;
  bool multicast = true;
  std::array<std::uint8_t, 4> multicast_group{239, 255, 42, 99};
  Version version() const { return Version{natnet_version[0], natnet_version[1]}; }
  bool operator==(const ServerInfo&) const = default;
};
std::vector<std::uint8_t> encode_server_info(const ServerInfo& s);
Decoded<ServerInfo> decode_server_info(std::span<const std::uint8_t> datagram);

/// NAT_RESPONSE / NAT_MESSAGESTRING with a text payload (NUL-terminated).
std::vector<std::uint8_t> encode_text(std::uint16_t id, const std::string& text);

// ---- model definitions (NAT_MODELDEF) -------------------------------------------------

struct MarkerSetDescription {
  std::string name;
  std::vector<std::string> markers;
  bool operator==(const MarkerSetDescription&) const = default;
};

struct RigidBodyMarkerDescription {
  Vec3f offset{0.0f, 0.0f, 0.0f};  ///< m, in the body frame
  std::int32_t active_label = 0;
  std::string name;  ///< 4.0+ only (empty before)
  bool operator==(const RigidBodyMarkerDescription&) const = default;
};

struct RigidBodyDescription {
  std::string name;
  std::int32_t id = 0;
  std::int32_t parent_id = -1;
  Vec3f offset{0.0f, 0.0f, 0.0f};  ///< m, from the parent
  std::vector<RigidBodyMarkerDescription> markers;
  bool operator==(const RigidBodyDescription&) const = default;
};

struct SkeletonDescription {
  std::string name;
  std::int32_t id = 0;
  std::vector<RigidBodyDescription> bones;
  bool operator==(const SkeletonDescription&) const = default;
};

struct CameraDescription {
  std::string name;
  Vec3f position{0.0f, 0.0f, 0.0f};
  std::array<float, 4> orientation{0.0f, 0.0f, 0.0f, 1.0f};
  bool operator==(const CameraDescription&) const = default;
};

/// Dataset types of NAT_MODELDEF.
inline constexpr std::int32_t kDatasetMarkerSet = 0;
inline constexpr std::int32_t kDatasetRigidBody = 1;
inline constexpr std::int32_t kDatasetSkeleton = 2;
inline constexpr std::int32_t kDatasetForcePlate = 3;
inline constexpr std::int32_t kDatasetDevice = 4;
inline constexpr std::int32_t kDatasetCamera = 5;
inline constexpr std::int32_t kDatasetAsset = 6;

/// NAT_MODELDEF payload: i32 dataset count, then per dataset i32 type, (4.1+: i32 byte
/// count), the description. Force plates and devices are parsed and skipped (3.x, 4.0) or
/// skipped by byte count (4.1); assets and unknown types are skipped by byte count (4.1),
/// and are an error before 4.1 (no way to find the next dataset).
struct ModelDefinitions {
  std::vector<MarkerSetDescription> marker_sets;
  std::vector<RigidBodyDescription> rigid_bodies;
  std::vector<SkeletonDescription> skeletons;
  std::vector<CameraDescription> cameras;
  std::uint32_t datasets_skipped = 0;  ///< force plates, devices, assets, unknown (decode only)
  /// The rigid body named `name` (exact match), or nullptr.
  const RigidBodyDescription* find(std::string_view name) const;
  /// The rigid body with id `id`, or nullptr.
  const RigidBodyDescription* find(std::int32_t id) const;
  bool operator==(const ModelDefinitions&) const = default;
};
/// Marker sets, rigid bodies, skeletons, cameras in that order, in the layout of `version`.
/// Empty vector if too large or the version is not supported.
std::vector<std::uint8_t> encode_model_definitions(const ModelDefinitions& m, Version version = kV41);
Decoded<ModelDefinitions> decode_model_definitions(std::span<const std::uint8_t> datagram, Version version = kV41);

// ---- coordinate frames --------------------------------------------------------------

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
