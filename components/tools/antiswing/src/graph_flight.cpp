#include "antiswing/tools/graph_flight.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "antiswing/bus/topics.hpp"
#include "antiswing/math/rotation.hpp"
#include "antiswing/recording/idl.hpp"
#include "antiswing/recording/mcap.hpp"

namespace antiswing::tools {

namespace {
std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
}  // namespace

const lockstep::GraphSetup& graph_setup(const std::filesystem::path& root, const std::string& graph) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<lockstep::GraphSetup>> cache;
  const std::string key = std::filesystem::absolute(root / graph).lexically_normal().string();
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, std::make_unique<lockstep::GraphSetup>(lockstep::load_graph_setup(root, graph))).first;
  return *it->second;
}

lockstep::GraphSetup flight_setup(const lockstep::GraphSetup& base, const sim::VehicleParams& vehicle,
                                  const sim::Scenario& scenario, const std::string& controller_name,
                                  const control::ControllerConfig& cfg, std::uint64_t seed, double rate_hz) {
  lockstep::GraphSetup s = base;
  if (!s.simulator) throw std::invalid_argument("eval: the graph " + s.file + " has no simulator");
  s.simulator->scenario = scenario;
  s.simulator->scenario.seed = seed;
  s.simulator->cfg.seed = 0;  // the scenario's seed, i.e. `seed`
  s.simulator->params = vehicle;
  if (s.mixer) s.mixer->vehicle = mixer_node::mixer_vehicle(vehicle);
  const Setpoint target = scenario.target();
  if (s.controller) {
    s.controller->cfg.controller = controller_name;
    s.controller->gains = cfg;
    s.controller->cfg.rate_hz = rate_hz;
    s.controller->cfg.hover_p_WB = {target.p_WB.x(), target.p_WB.y(), target.p_WB.z()};
    s.controller->cfg.hover_psi = target.psi;
  }
  if (s.estimator) {
    s.estimator->rate_hz = rate_hz;  // vehicle/state at the control rate
    s.estimator->filter.cable_length = vehicle.cable_length;
    if (!scenario.sensors.swing.enabled) s.estimator->filter.require_swing = false;
  }
  return s;
}

/// The flight's bus traffic as MCAP, as the recorder writes it (docs/recording.md): one
/// channel per topic, schema = the topic's OMG IDL with its includes resolved (encoding
/// omgidl), message = the sample's CDR bytes (encapsulation header + XCDR1 little endian,
/// serialised by the Fast DDS type support of the generated type), publish_time = the
/// sample's timestamp_sample. log_time = the wall-clock time (CLOCK_REALTIME) of the run's
/// start + the simulated time since the first tick.
class McapTap {
 public:
  McapTap(const std::filesystem::path& file, std::filesystem::path idl_dir, std::int64_t t_start_ns)
      : out_(file, std::ios::binary | std::ios::trunc),
        sink_(out_),
        writer_(sink_, recording::McapWriterOptions{}),
        idl_dir_(std::move(idl_dir)),
        t_start_ns_(t_start_ns),
        epoch_ns_(static_cast<std::uint64_t>(
            std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
                .count())) {
    if (!out_) throw std::runtime_error("cannot create " + file.string());
  }
  McapTap(const McapTap&) = delete;
  McapTap& operator=(const McapTap&) = delete;
  ~McapTap() {
    try {
      writer_.finish();
    } catch (const std::exception&) {  // a destructor does not throw: the file stays readable up to its last chunk
    }
  }

  void on_sample(const bus::detail::ErasedTopic& t, const void* sample, std::int64_t t_ns) {
    Channel& ch = channel(t);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(ch.type->m_typeSize);
    if (!ch.type->serialize(const_cast<void*>(sample), &payload)) return;
    const std::span<const std::uint8_t> bytes(payload.data, payload.length);
    const auto log_time = epoch_ns_ + static_cast<std::uint64_t>(t_ns - t_start_ns_);
    std::uint64_t publish_time = static_cast<std::uint64_t>(t_ns);
    // Every struct of idl/ starts with `unsigned long long timestamp_sample` (little endian after the header).
    if (bytes.size() >= 12 && bytes[0] == 0x00 && bytes[1] == 0x01) {
      publish_time = 0;
      for (int i = 7; i >= 0; --i) publish_time = (publish_time << 8) | bytes[4 + static_cast<std::size_t>(i)];
    }
    writer_.write_message(ch.id, ch.sequence++, log_time, publish_time, bytes);
  }

 private:
  class StreamSink final : public recording::ByteSink {
   public:
    explicit StreamSink(std::ofstream& os) : os_(os) {}
    void write(std::span<const std::uint8_t> bytes) override {
      os_.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    }
    void flush() override { os_.flush(); }

   private:
    std::ofstream& os_;
  };
  struct Channel {
    std::uint16_t id = 0;
    std::uint32_t sequence = 0;
    std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type;
  };
  Channel& channel(const bus::detail::ErasedTopic& t) {
    const std::string name(t.info->name);
    auto it = channels_.find(name);
    if (it != channels_.end()) return it->second;
    const std::string type_name(t.info->type_name);
    auto s = schemas_.find(type_name);
    if (s == schemas_.end()) {
      const auto load = [this](const std::string& f) -> std::optional<std::string> {
        std::ifstream in(idl_dir_ / f);
        if (!in) return std::nullopt;
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
      };
      const std::string text = recording::resolve_idl_includes(recording::idl_file_for_type(type_name), load);
      s = schemas_.emplace(type_name, writer_.add_schema(type_name, "omgidl", text)).first;
    }
    Channel ch;
    ch.id = writer_.add_channel(s->second, name, "cdr");
    ch.type.reset(t.make_fastdds_type());
    return channels_.emplace(name, std::move(ch)).first->second;
  }

  std::ofstream out_;
  StreamSink sink_;
  recording::McapWriter writer_;
  std::filesystem::path idl_dir_;
  std::int64_t t_start_ns_;
  std::uint64_t epoch_ns_;
  std::map<std::string, std::uint16_t> schemas_;
  std::map<std::string, Channel> channels_;
};

GraphFlight::GraphFlight(const sim::VehicleParams& vehicle, const sim::Scenario& scenario,
                         const std::string& controller_name, const control::ControllerConfig& cfg, std::uint64_t seed,
                         double rate_hz, const RunOptions& opt)
    : sp_(scenario.target()),
      omega_hover_(sim::hover_rotor_speeds(vehicle, scenario.payload_attached)),
      graph_(std::make_unique<lockstep::LockstepGraph>(
          flight_setup(graph_setup(opt.root, opt.graph), vehicle, scenario, controller_name, cfg, seed,
                       rate_hz > 0.0 ? rate_hz : cfg.rate_hz),
          lockstep::OperatorOptions{.setpoint = scenario.target()})),
      wrench_sub_(graph_->bus().subscriber(bus::topics::kControlWrench)),
      alloc_sub_(graph_->bus().subscriber(bus::topics::kAllocation)),
      arm_deadline_ns_(graph_->now() + to_ns(opt.arm_timeout_s)) {
  if (graph_->simulator() == nullptr) throw std::invalid_argument("eval: the graph has no simulator");
  if (!opt.mcap.empty()) {
    mcap_ = std::make_unique<McapTap>(opt.mcap, opt.root / "idl", graph_->now());
    graph_->bus().set_tap(
        [this](const bus::detail::ErasedTopic& t, const void* s, std::int64_t t_ns) { mcap_->on_sample(t, s, t_ns); });
  }
}

GraphFlight::~GraphFlight() {
  if (mcap_) graph_->bus().set_tap({});
}

void GraphFlight::poll_observers() {
  wrench_sub_.on_sample([this](const msg::ControlWrench& w) { u1_ = w.u1(); });
  wrench_sub_.poll();
  alloc_sub_.on_sample([this](const msg::AllocationStatus& a) { saturated_ += a.saturated() ? 1 : 0; });
  alloc_sub_.poll();
}

void GraphFlight::step() {
  const auto& sim = graph_->simulator()->simulation();
  const double before = sim.scenario_time();
  while (!done()) {
    graph_->step();
    poll_observers();
    if (sim.scenario_time() != before) return;
    if (!graph_->armed_at() && graph_->now() > arm_deadline_ns_) {
      const auto s = graph_->safety_state();
      not_armed_ = "not armed within the arm timeout (safety state " + (s ? std::to_string(*s) : std::string("none")) +
                   ", mixer state " + (graph_->mixer_state() ? std::to_string(*graph_->mixer_state()) : "none") + ")";
    }
  }
}

bool GraphFlight::done() const { return !not_armed_.empty() || graph_->simulator()->simulation().done(); }
double GraphFlight::time() const { return graph_->simulator()->simulation().scenario_time(); }
const State8& GraphFlight::truth() const { return graph_->simulator()->simulation().truth(); }
Vector4d GraphFlight::rotor_speeds() const { return graph_->simulator()->simulation().plant().rotor_speeds(); }
Vector3d GraphFlight::wind_W() const { return graph_->simulator()->simulation().disturbance().wind_W; }
control::ControllerStatus GraphFlight::controller_status() const {
  auto* c = graph_->controller();
  return c != nullptr ? c->controller().status() : control::ControllerStatus{};
}
std::uint64_t GraphFlight::rejected_states() const {
  auto* c = graph_->controller();
  return c != nullptr ? c->stats().rejected_states : 0;
}

TraceRow trace_row(const GraphFlight& loop, double t, const Errors& e) {
  TraceRow r;
  r.t = t;
  r.e_p = e.e_p;
  r.att_deg = e.att * math::kRadToDeg;
  r.swing_deg = e.swing * math::kRadToDeg;
  r.u1 = loop.u1();
  const auto st = loop.controller_status();
  r.gamma = st.gamma;
  r.kappa0 = st.kappa_hat[0];
  r.rho = st.rho;
  return r;
}

RunResult run_closed_loop(const sim::VehicleParams& vehicle, const sim::Scenario& scenario_in,
                          const std::string& controller_name, const control::ControllerConfig& cfg, std::uint64_t seed,
                          const RunOptions& opt) {
  sim::Scenario scenario = scenario_in;
  if (opt.duration > 0.0) scenario.duration = opt.duration;
  const double rate = opt.controller_rate_hz > 0.0 ? opt.controller_rate_hz : cfg.rate_hz;
  GraphFlight loop(vehicle, scenario, controller_name, cfg, seed, rate, opt);
  MetricsAccumulator acc(scenario, loop.hover_rotor_speeds());
  RunResult out;
  double next_trace = 0.0;
  while (!loop.done()) {
    loop.step();
    if (!loop.not_armed().empty()) {
      acc.diverge(0.0, loop.not_armed());
      break;
    }
    const double t = loop.time();
    const State8& x = loop.truth();
    if (std::string why = divergence_reason(x); !why.empty()) {
      if (!loop.failsafe_reason().empty()) why += " after a failsafe landing: " + loop.failsafe_reason();
      acc.diverge(t, why);
      break;
    }
    const Errors e = errors(x, loop.setpoint());
    acc.add(t, e, loop.rotor_speeds());
    if (opt.record_trace && t >= next_trace - 1e-9) {
      next_trace += 1.0 / opt.trace_rate_hz;
      out.trace.push_back(trace_row(loop, t, e));
    }
  }
  out.metrics = acc.finish(loop.time(), loop.rejected_states(), loop.saturated_steps());
  return out;
}

}  // namespace antiswing::tools
