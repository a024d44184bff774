#pragma once
/// The algorithm half of the topic tools (antiswing-topic, docs/tools.md): what the Cyclone DDS
/// observer saw, turned into text. No DDS header, no clock: endpoints, samples and times come
/// in as arguments.
///   - the `topic list` table: endpoints of the built-in topics DCPSPublication /
///     DCPSSubscription grouped per topic, with their QoS and endpoint counts;
///   - the DDS request/offer (RxO) rules of the policies the graph sets, naming the policy a
///     reader's request fails on;
///   - the `topic hz` and `topic delay` statistics over a sliding window;
///   - a decoded sample (recording::CdrSample) as JSON or YAML for `topic echo`;
///   - command-line values (vectors), the `antiswing safety` and mixer-state descriptions.
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "antiswing/recording/idl.hpp"

namespace antiswing::topic {

/// The QoS policies of one endpoint that decide matching in this graph (docs/topics.md).
struct EndpointQos {
  bool reliable = false;         ///< RELIABLE (true) or BEST_EFFORT
  bool transient_local = false;  ///< TRANSIENT_LOCAL or stronger (true) or VOLATILE
  bool keep_all = false;         ///< KEEP_ALL history (depth ignored) or KEEP_LAST
  std::int32_t depth = 1;        ///< KEEP_LAST depth, samples; 0: not announced in discovery
  std::int64_t deadline_ns = 0;  ///< DEADLINE period, ns; 0 = infinite
  bool operator==(const EndpointQos&) const = default;
};

/// "BEST_EFFORT VOLATILE KEEP_LAST 1 deadline 100 ms" (deadline "inf" when infinite).
std::string describe_qos(const EndpointQos& q);

/// One endpoint of a built-in topic sample.
struct Endpoint {
  std::string topic;        ///< DDS topic name
  std::string type;         ///< DDS type name
  std::string participant;  ///< participant GUID prefix, hex
  bool writer = false;      ///< DCPSPublication (true) or DCPSSubscription
  EndpointQos qos;
};

/// One row of `topic list`.
struct TopicEntry {
  std::string name;
  std::vector<std::string> types;         ///< distinct type names (more than one: a conflict)
  int publishers = 0;                     ///< writers seen
  int subscribers = 0;                    ///< readers seen
  std::vector<EndpointQos> writer_qos;    ///< distinct writer QoS, in order seen
  std::vector<EndpointQos> reader_qos;    ///< distinct reader QoS, in order seen
  std::vector<std::string> incompatible;  ///< "reader RELIABLE vs writer BEST_EFFORT: RELIABILITY" per pair
};

/// Groups endpoints per topic, sorted by topic name; flags reader/writer QoS pairs that cannot match.
std::vector<TopicEntry> group_topics(const std::vector<Endpoint>& endpoints);

/// The `topic list` text: one block per topic (name, type, counts, writer and reader QoS).
std::string format_topic_list(const std::vector<TopicEntry>& topics);
/// The same as one JSON array.
nlohmann::ordered_json topic_list_json(const std::vector<TopicEntry>& topics);

/// The first policy (DDS name: "RELIABILITY", "DURABILITY", "DEADLINE") whose request is not
/// satisfied by the offer, or nullopt when a reader `requested` matches a writer `offered`.
/// History and depth never prevent a match.
std::optional<std::string> incompatible_policy(const EndpointQos& offered, const EndpointQos& requested);

/// Summary of a window of values (periods or ages), s.
struct WindowSummary {
  std::size_t count = 0;  ///< values in the window
  double mean = 0.0;
  double min = 0.0;
  double max = 0.0;
  double stddev = 0.0;  ///< population standard deviation
};

/// Sliding window of the last `capacity` values, s.
class Window {
 public:
  explicit Window(std::size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {}
  void add(double v);
  WindowSummary summary() const;
  std::size_t size() const { return values_.size(); }

 private:
  std::size_t capacity_;
  std::deque<double> values_;
};

/// `topic hz`: periods between successive arrivals (receive time, ns), over a window.
class RateMeter {
 public:
  explicit RateMeter(std::size_t window) : periods_(window) {}
  /// One sample received at `t_ns`. Arrival times that do not increase are ignored.
  void on_sample(std::int64_t t_ns);
  /// Rate = 1 / mean period, Hz (0 with fewer than two samples).
  double rate_hz() const;
  WindowSummary periods() const { return periods_.summary(); }
  std::uint64_t samples() const { return samples_; }
  /// "rate 49.98 Hz  period mean 20.01 ms  min 18.20 ms  max 22.10 ms  std 0.80 ms  window 99"
  std::string line() const;

 private:
  Window periods_;
  std::optional<std::int64_t> last_ns_;
  std::uint64_t samples_ = 0;
};

/// `topic delay`: age of each sample at arrival, now - timestamp_sample (same clock: the
/// machine's CLOCK_MONOTONIC, every antiswing process stamps with it).
class DelayMeter {
 public:
  explicit DelayMeter(std::size_t window) : ages_(window) {}
  void on_sample(std::int64_t now_ns, std::uint64_t timestamp_sample_ns);
  WindowSummary ages() const { return ages_.summary(); }
  std::uint64_t samples() const { return samples_; }
  /// "delay mean 20.31 ms  min 20.05 ms  max 21.90 ms  std 0.30 ms  window 100"
  std::string line() const;

 private:
  Window ages_;
  std::uint64_t samples_ = 0;
};

/// A decoded sample of struct `type` of `schema` as nested JSON: "q[3]" -> {"q": [.., .., .., x]},
/// "a.b" -> {"a": {"b": ..}}; integers as integers (64-bit ones exact), floating point as
/// numbers, booleans as booleans, text fields as strings.
nlohmann::ordered_json sample_to_json(const recording::CdrSample& sample, const recording::IdlSchema& schema,
                                      const std::string& type);

/// Block-style YAML of a JSON value (objects as "key: value" lines, arrays of scalars in flow
/// style "[1, 2, 3]"), no trailing document marker.
std::string to_yaml(const nlohmann::ordered_json& j);

/// "1,2,3", "1 2 3", "[1, 2, 3]" -> three finite numbers; nullopt for anything else.
std::optional<std::array<double, 3>> parse_vector3(std::string_view text);

/// Names of SafetyStatus.state / MixerStatus.state values (idl/), "UNKNOWN(n)" otherwise.
std::string safety_state_name(int state);
std::string mixer_state_name(int state);
/// Rule names of a SafetyStatus rule bitmask, "GEOFENCE,TILT"; "none" for 0.
std::string rule_names(std::uint32_t mask);

/// The SafetyStatus fields `antiswing safety` prints (idl/safety_status.idl).
struct SafetyView {
  int state = 0;
  int previous_state = 0;
  std::uint32_t violated_rules = 0;
  std::uint32_t cause_rules = 0;
  int worst_rule = 255;
  double worst_value = 0.0;
  double worst_limit = 0.0;
  std::uint32_t transitions = 0;
  std::uint64_t non_finite_samples = 0;
  std::string reason;
};

/// One line: "WARNING (was NOMINAL): SWING_ANGLE 11.5 deg > limit 10.0 deg; violated SWING_ANGLE;
/// reason "..."; transitions 3, non-finite samples 0". Angles in degrees, other rules in SI.
std::string describe_safety(const SafetyView& s);

}  // namespace antiswing::topic
