// The running daemon: builds every component of one run in dependency order, runs the
// io_context on the calling thread, and tears down in reverse order.
//
// Threads (docs/ARCHITECTURE.md): the capture thread fills an SpscQueue<Frame>; the
// pipeline thread pops it and runs every stage; the calling thread runs the one
// boost::asio io_context (signals, timers, sd_notify, the UDP heading and observer
// receivers, the pose sender). The live view serves from its own thread.
// A Daemon is owned by the main thread; run() blocks until SIGTERM/SIGINT, the end of
// the source, --run-for-s or --run-for-frames.
#pragma once
#include <memory>

#include "twinsight/daemon/app_config.hpp"
#include "twinsight/daemon/options.hpp"

namespace twinsight::daemon {

class Daemon {
 public:
  Daemon(DaemonOptions options, std::shared_ptr<const AppConfig> config);
  /// Stops the threads and inputs still running (after a failed start-up) and frees the
  /// components in reverse dependency order.
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  /// Starts, serves and stops. Returns the exit code: 0 clean stop, 2 start-up failure
  /// (logged, naming the key and value). Start-up errors the config parser did not catch
  /// (a port in use, a key file with loose permissions) throw, naming the thing.
  int run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twinsight::daemon
