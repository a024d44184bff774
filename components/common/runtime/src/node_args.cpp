#include "antiswing/runtime/node_args.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "antiswing/runtime/lock_memory.hpp"
#include "antiswing/runtime/shutdown.hpp"

namespace antiswing::runtime {

void add_common_options(CLI::App& app, CommonArgs& args) {
  app.add_option("--config", args.config, "YAML configuration file of this component");
  app.add_option("--domain", args.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--log-level", args.log_level, "log level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
}

void setup_logging(std::string_view name, std::string_view level) {
  auto logger = spdlog::stderr_color_mt(std::string(name));
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  logger->set_level(spdlog::level::from_str(std::string(level)));
  spdlog::set_default_logger(logger);
}

int run_main(std::string_view name, CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  const std::string prog(name);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return kExitOk;
  } catch (const CLI::Success&) {
    return kExitOk;  // e.g. --config-docs printed its table
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\n", prog.c_str(), e.what());
    return kExitBadInput;
  }
  try {
    // The log level was validated by the CLI check above.
    const auto* level = app.get_option("--log-level");
    setup_logging(name, level->empty() ? "info" : level->as<std::string>());
    const LockMemoryResult lock = apply_lock_memory_request(std::getenv(kLockMemoryEnv));
    if (lock.applied) {
      spdlog::info("{}", lock.message);
    } else if (lock.requested) {
      spdlog::warn("{}", lock.message);
    }
    install_shutdown_handlers();
    return body();
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", prog.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", prog.c_str(), e.what());
    return kExitFailure;
  }
}

}  // namespace antiswing::runtime
