// antiswing-record: record the graph to MCAP, inspect, plot and repair recordings, and serve
// the Foxglove WebSocket live view (docs/recording.md).
//   antiswing-record record --out RUN.mcap [--topics T,...] [--duration S]
//   antiswing-record info RUN.mcap
//   antiswing-record plot RUN.mcap [--out DIR]
//   antiswing-record repair RUN.mcap [--out FIXED.mcap]
//   antiswing-record view [--port P] [--client-publish]
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/recording/cyclone_cdr.hpp"
#include "antiswing/recording/flight_plot.hpp"
#include "antiswing/recording/recording_node.hpp"
#include "antiswing/recording/ws_bridge.hpp"
#include "antiswing/runtime/clock.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/runtime/node_args.hpp"
#include "antiswing/runtime/shutdown.hpp"

namespace fs = std::filesystem;
namespace rec = antiswing::recording;
namespace rt = antiswing::runtime;
namespace bus = antiswing::bus;

namespace {

/// The topics named (all of the graph if none); throws config::ConfigError for an unknown one.
std::vector<bus::TopicInfo> select_topics(const std::vector<std::string>& names) {
  std::vector<bus::TopicInfo> out;
  if (names.empty()) return {bus::topic_info::kAll.begin(), bus::topic_info::kAll.end()};
  for (const auto& n : names) {
    const bus::TopicInfo* t = bus::find_topic(n);
    if (!t) throw antiswing::config::ConfigError("--topics: unknown topic '" + n + "' (see docs/topics.md)");
    out.push_back(*t);
  }
  return out;
}

rec::McapContents load(const fs::path& file, std::uint64_t* size = nullptr) {
  const auto bytes = rec::read_file(file);
  if (size) *size = bytes.size();
  try {
    return rec::read_mcap(bytes);
  } catch (const rec::McapError& e) {
    throw std::runtime_error(file.string() + ": corrupt MCAP file: " + e.what());
  }
}

void warn_truncated(const fs::path& file, const rec::McapContents& c) {
  if (!c.truncated) return;
  std::fprintf(stderr,
               "antiswing-record: warning: %s is truncated at byte %llu (%s); using the %zu messages before it "
               "(antiswing-record repair %s rewrites its summary)\n",
               file.c_str(), static_cast<unsigned long long>(c.truncated_at), c.truncation_reason.c_str(),
               c.messages.size(), file.c_str());
}

int run_record(const rt::CommonArgs& args, const std::string& out, const std::vector<std::string>& topic_names,
               const std::string& idl_dir, double duration_s) {
  const auto cfg = rt::load_config<rec::RecordingConfig>(args);
  const auto topics = select_topics(topic_names);
  rec::IdlCatalog idl(rec::find_idl_dir(idl_dir));
  bus::CycloneParticipant dp(args.domain);
  rec::CycloneCdrSource source(dp, topics, cfg.reader_depth);
  rec::FileSink sink(out, cfg.fsync);
  rec::McapWriterOptions wo;
  wo.compression = rec::compression_from_name(cfg.compression);
  wo.chunk_size = static_cast<std::size_t>(cfg.chunk_size_kib * 1024.0);
  wo.library = "antiswing-record";
  rec::McapWriter writer(sink, wo);
  rec::RecorderNode node(source, writer, idl, cfg);
  rt::WallClock clock;
  rt::FixedRateLoop loop(clock, cfg.rate_hz);
  spdlog::info("recording {} topics on domain {} to {} ({} chunks, every {} s or {} KiB)", topics.size(), args.domain,
               out, cfg.compression, cfg.chunk_period_s, cfg.chunk_size_kib);
  std::printf("ready\n");
  std::fflush(stdout);
  const std::int64_t start = clock.now_ns();
  const auto end_ns = duration_s > 0 ? start + static_cast<std::int64_t>(duration_s * 1e9) : 0;
  loop.run([&](std::int64_t t_ns) { node.step(t_ns); },
           [&] { return !rt::shutdown_requested() && (end_ns == 0 || clock.now_ns() < end_ns); });
  node.finish(clock.now_ns());
  for (std::size_t i = 0; i < topics.size(); ++i) {
    const auto& c = node.counters()[i];
    if (c.messages > 0 || c.undecodable > 0) {
      spdlog::info("  {}: {} messages{}", topics[i].name, c.messages,
                   c.undecodable ? " (" + std::to_string(c.undecodable) + " not decodable with the schema)" : "");
    }
  }
  std::printf("recorded %llu messages in %u chunks to %s\n", static_cast<unsigned long long>(node.total_messages()),
              writer.chunk_count(), out.c_str());
  return 0;
}

int run_info(const fs::path& file) {
  std::uint64_t size = 0;
  const auto c = load(file, &size);
  std::fputs(rec::format_info(file.string(), size, c).c_str(), stdout);
  return 0;
}

int run_plot(const fs::path& file, fs::path out, const std::string& title) {
  const auto c = load(file);
  warn_truncated(file, c);
  rec::FlightTrace trace;
  try {
    trace = rec::extract_flight_trace(c);
  } catch (const rec::McapError& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  if (out.empty()) out = file.parent_path() / (file.stem().string() + "_plots");
  fs::create_directories(out);
  std::ofstream(out / "flight.csv") << rec::flight_csv(trace);
  std::ofstream(out / "safety.csv") << rec::safety_csv(trace);
  std::ofstream(out / "plots.gp") << rec::flight_gnuplot_script(title.empty() ? file.filename().string() : title,
                                                                !trace.safety.empty());
  if (!trace.had_setpoint)
    std::fprintf(stderr, "antiswing-record: warning: no setpoint in the recording; errors are against 0\n");
  if (trace.undecodable)
    std::fprintf(stderr, "antiswing-record: warning: %zu messages did not decode\n", trace.undecodable);
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    throw std::runtime_error("gnuplot not found (the data and plots.gp are in " + out.string() + ")");
  }
  const std::string cmd = "cd '" + out.string() + "' && gnuplot plots.gp";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("gnuplot failed on " + (out / "plots.gp").string());
  for (const char* png : {"position_error.png", "attitude_error.png", "swing_angles.png", "safety_state.png"}) {
    std::printf("%s\n", (out / png).c_str());
  }
  return 0;
}

int run_repair(const fs::path& file, fs::path out, const std::string& compression) {
  const auto bytes = rec::read_file(file);
  rec::McapContents before;
  std::vector<std::uint8_t> fixed;
  try {
    before = rec::read_mcap(bytes);
    fixed = rec::repair_mcap(bytes, rec::compression_from_name(compression));
  } catch (const rec::McapError& e) {
    throw std::runtime_error(file.string() + ": cannot repair: " + e.what());
  }
  warn_truncated(file, before);
  const bool in_place = out.empty();
  if (in_place) out = file;
  const fs::path tmp = out.string() + ".tmp";
  {
    rec::FileSink sink(tmp, true);
    sink.write(fixed);
    sink.flush();
  }
  fs::rename(tmp, out);
  std::printf("%s: %zu messages, %zu channels, summary written%s\n", out.c_str(), before.messages.size(),
              before.channels.size(), in_place ? " (in place)" : "");
  return 0;
}

int run_view(const rt::CommonArgs& args, std::optional<int> port, const std::vector<std::string>& topic_names,
             const std::string& idl_dir, bool client_publish) {
  auto cfg = rt::load_config<rec::RecordingConfig>(args);
  if (port) cfg.view_port = *port;
  if (client_publish) cfg.view_client_publish = true;
  if (cfg.view_port < 0 || cfg.view_port > 65535) throw antiswing::config::ConfigError("--port: 0..65535");
  const auto topics = select_topics(topic_names);
  rec::IdlCatalog idl(rec::find_idl_dir(idl_dir));
  bus::CycloneParticipant dp(args.domain);
  rec::CycloneCdrSource source(dp, topics, cfg.reader_depth);
  std::optional<rec::CycloneSimCommandSink> sim_sink;
  if (cfg.view_client_publish) sim_sink.emplace(dp, idl.idl_for(std::string(bus::topic_info::kSimCommand.type_name)));
  rec::WsBridge bridge;
  rec::WsTransport transport(static_cast<std::uint16_t>(cfg.view_port), rec::FoxgloveServer::kSubprotocol, bridge);
  rec::LiveViewNode node(source, bridge, idl, cfg, sim_sink ? &*sim_sink : nullptr);
  bridge.attach(&transport, &node.server());
  rt::WallClock clock;
  rt::FixedRateLoop loop(clock, cfg.rate_hz);
  spdlog::info("live view of {} topics on domain {}; client publish {}", topics.size(), args.domain,
               cfg.view_client_publish ? "on sim/command" : "disabled");
  std::printf("listening on ws://127.0.0.1:%u\nready\n", transport.port());
  std::fflush(stdout);
  loop.run(
      [&](std::int64_t t_ns) {
        transport.poll();
        node.step(t_ns);
        transport.poll();
      },
      [] { return !rt::shutdown_requested(); });
  transport.stop();
  const auto& n = node.server().counters();
  spdlog::info(
      "live view stopped: {} messages sent ({} dropped for slow clients), {} malformed client messages, "
      "{} client publishes ({} refused)",
      n.messages_sent, transport.dropped_frames(), n.malformed, n.client_publishes, n.refused_publishes);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"antiswing-record: MCAP recording, info, plots, repair and the Foxglove live view (docs/recording.md)"};
  app.require_subcommand(1);
  rt::add_config_docs_flag<rec::RecordingConfig>(app);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|critical|off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  // --config and --domain belong to the subcommands that use DDS (antiswing-record record --domain 3 ...).
  const auto dds_options = [](CLI::App& sub, rt::CommonArgs& a) {
    sub.add_option("--config", a.config, "config/recording.yaml-style file (default: built-in defaults)");
    sub.add_option("--domain", a.domain, "DDS domain id")->check(CLI::Range(0, 232));
  };

  rt::CommonArgs rec_args, view_args;
  std::string out, idl_dir, plot_out, title, repair_out, compression = "zstd", file;
  std::vector<std::string> topics, view_topics;
  double duration = 0.0;
  std::optional<int> port;
  bool client_publish = false;

  auto* record = app.add_subcommand("record", "record topics of the graph (Cyclone DDS observer) to an MCAP file");
  dds_options(*record, rec_args);
  record->add_option("--out,-o", out, "the MCAP file to write")->required();
  record->add_option("--topics", topics, "topics to record (default: every topic of the graph)")->delimiter(',');
  record->add_option("--idl-dir", idl_dir, "directory of the .idl files (default: the repository's idl/)");
  record->add_option("--duration", duration, "stop after this many seconds (default: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);

  auto* info = app.add_subcommand("info", "channels, message counts, rates and duration of a recording");
  info->add_option("file", file, "MCAP file")->required();

  auto* plot = app.add_subcommand("plot", "position error, attitude error, swing angles and safety state as PNG");
  plot->add_option("file", file, "MCAP file")->required();
  plot->add_option("--out,-o", plot_out, "output directory (default: <file stem>_plots next to the file)");
  plot->add_option("--title", title, "figure title (default: the file name)");

  auto* repair = app.add_subcommand("repair", "rewrite a truncated recording with summary and footer");
  repair->add_option("file", file, "MCAP file")->required();
  repair->add_option("--out,-o", repair_out, "write the repaired file here (default: replace the file)");
  repair->add_option("--compression", compression, "chunk compression of the rewritten file")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));

  auto* view = app.add_subcommand("view", "Foxglove WebSocket live view (foxglove.websocket.v1) on 127.0.0.1");
  dds_options(*view, view_args);
  view->add_option("--port", port, "TCP port (default: view_port of the config; 0: any free port)");
  view->add_option("--topics", view_topics, "topics to serve (default: every topic of the graph)")->delimiter(',');
  view->add_option("--idl-dir", idl_dir, "directory of the .idl files (default: the repository's idl/)");
  view->add_flag("--client-publish", client_publish, "accept client publishes on sim/command");

  return rt::run_main("antiswing-record", app, argc, argv, [&]() -> int {
    if (record->parsed()) return run_record(rec_args, out, topics, idl_dir, duration);
    if (info->parsed()) return run_info(file);
    if (plot->parsed()) return run_plot(file, plot_out, title);
    if (repair->parsed()) return run_repair(file, repair_out, compression);
    return run_view(view_args, port, view_topics, idl_dir, client_publish);
  });
}
