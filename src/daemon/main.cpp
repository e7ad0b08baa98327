// twinsightd's entry: command line, logging, config; then the Daemon (daemon.hpp).
// Start-up failures (bad command line, bad config, a source that cannot be opened) log a
// clear message and return 2; at run time failures are logged, counted and survived.
#include "twinsight/daemon/main.hpp"

#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <string>

#include "twinsight/daemon/app_config.hpp"
#include "twinsight/daemon/daemon.hpp"
#include "twinsight/daemon/options.hpp"

namespace twinsight::daemon {
namespace {

void setup_logging() {
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e [%l] %v");
  spdlog::flush_on(spdlog::level::trace);  // line by line into the journal / a pipe
}

/// --check-config FILE: prints "FILE: OK" (exit 0) or the error naming file and key (exit 2).
int check_config(const std::string& path) {
  const std::string err = check_config_file(path);
  if (err.empty()) {
    std::printf("%s: OK\n", path.c_str());
    return 0;
  }
  std::fprintf(stderr, "%s\n", err.c_str());
  return 2;
}

/// --config FILE, else /etc/twinsight/twinsight.yaml when it exists, else the embedded
/// default. Throws config::ConfigError naming the file and key.
std::shared_ptr<AppConfig> load_config(DaemonOptions& opt) {
  std::error_code ec;
  if (!opt.config_given && std::filesystem::exists(kDefaultConfigPath, ec)) {
    opt.config_path = kDefaultConfigPath;
    opt.config_given = true;
  }
  if (opt.config_given) return std::make_shared<AppConfig>(load_app_config(opt.config_path));
  return std::make_shared<AppConfig>(
      load_app_config_text(embedded_default_config(), kEmbeddedConfigName));
}

void log_config(const AppConfig& cfg) {
  spdlog::debug(
      "config loaded: {}: source {}, {} robots on the heading receiver, {} robot ids to identify, "
      "observer {}, pose output {}, live view {}, status every {} s",
      cfg.file, cfg.source.uri, cfg.heading_receiver.robots.size(), cfg.identifier.robot_ids.size(),
      cfg.observer.mode == net::ObserverMode::kState ? "state" : "static",
      cfg.pose_output.enabled ? "on" : "off", cfg.live_view.enabled ? "on" : "off",
      cfg.logging.status_period_s);
}

}  // namespace

int daemon_main(int argc, char** argv) {
  // Until the signal_set takes over (Daemon::run), an early SIGHUP must not
  // kill the process (its default action): ignore it.
  std::signal(SIGHUP, SIG_IGN);
  ParsedOptions parsed = parse_daemon_options(argc, argv);
  if (parsed.outcome == ParseOutcome::kExit) return parsed.exit_code;
  DaemonOptions& opt = parsed.options;
  if (!opt.check_path.empty()) return check_config(opt.check_path);
  setup_logging();
  // The pipeline thread runs single-threaded: no OpenCV worker pool competing with the
  // capture and network threads on 2 cores.
  cv::setNumThreads(0);
  std::shared_ptr<AppConfig> cfg;
  try {
    cfg = load_config(opt);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  spdlog::set_level(
      spdlog::level::from_str(opt.log_level.empty() ? cfg->logging.level : opt.log_level));
  log_config(*cfg);
  try {
    Daemon d(opt, cfg);
    return d.run();
  } catch (const std::exception& e) {
    spdlog::critical("start-up failed: {}", e.what());
    return 2;
  }
}

}  // namespace twinsight::daemon
