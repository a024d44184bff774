#pragma once
/// The flags every antiswing process accepts, and the one way to turn bad input into
/// "one line on stderr, exit code 2" (docs/runtime.md).
///
///   int main(int argc, char** argv) {
///     antiswing::runtime::CommonArgs args;
///     CLI::App app{"antiswing controller"};
///     antiswing::runtime::add_common_options(app, args);
///     ... app.add_option(...) for node-specific flags
///     return antiswing::runtime::run_main("controller", app, argc, argv, [&] {
///       const auto cfg = antiswing::runtime::load_config<ControllerConfig>(args);
///       ... run; return 0;
///     });
///   }
#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include <iostream>

#include "antiswing/config/doc_writer.hpp"
#include "antiswing/config/yaml_loader.hpp"

namespace antiswing::runtime {

/// Exit codes of every antiswing process.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   ///< runtime failure (DDS, device, ...)
inline constexpr int kExitBadInput = 2;  ///< bad command line or bad configuration

/// Values of the common flags.
struct CommonArgs {
  std::string config;              ///< --config FILE; empty: the struct's defaults
  int domain = 0;                  ///< --domain N, DDS domain id (0..232)
  std::string log_level = "info";  ///< --log-level trace|debug|info|warn|error|critical|off
};

/// Adds --config, --domain, --log-level to `app`.
void add_common_options(CLI::App& app, CommonArgs& args);

/// The config struct T from args.config (defaults if no --config was given).
/// Throws config::ConfigError (one line naming file, key, value, expectation).
template <class T>
T load_config(const CommonArgs& args) {
  if (args.config.empty()) {
    T cfg{};
    config::validate(cfg, "<defaults>");
    return cfg;
  }
  return config::load_file<T>(args.config);
}

/// Adds --config-docs: print the Markdown key table of T (key, type, default, unit, range,
/// description) on stdout and exit 0. docs/config.md is generated from it.
template <class T>
void add_config_docs_flag(CLI::App& app) {
  app.add_flag_callback(
      "--config-docs",
      [] {
        config::write_markdown<T>(std::cout);
        throw CLI::Success();
      },
      "print every key of the --config file (unit, range, default) as Markdown and exit");
}

/// Configures spdlog: level from `level`, pattern "[time] [name] [level] msg" on stderr.
void setup_logging(std::string_view name, std::string_view level);

/// Parses the command line, sets up logging and shutdown handlers, runs `body`. Returns:
/// kExitBadInput with one line on stderr for a bad command line or a ConfigError thrown by
/// `body`; kExitFailure with one line for any other exception; otherwise body's result.
/// --help prints the usage and returns kExitOk.
int run_main(std::string_view name, CLI::App& app, int argc, char** argv, const std::function<int()>& body);

}  // namespace antiswing::runtime
