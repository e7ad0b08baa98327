// Thread-safe hand-over of immutable config snapshots from the thread that
// (re)loads the config (the Asio thread, on SIGHUP) to the pipeline thread,
// which checks a generation counter once per frame (one atomic load) and
// takes the new snapshot only when it changed. Thread-safe.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include "twinsight/daemon/app_config.hpp"

namespace twinsight::daemon {

class ConfigHandover {
 public:
  /// Generation 1 is `initial`.
  explicit ConfigHandover(std::shared_ptr<const AppConfig> initial)
      : current_(std::move(initial)) {}

  /// Publishes a new snapshot; returns its generation.
  std::uint64_t publish(std::shared_ptr<const AppConfig> next) {
    std::lock_guard<std::mutex> lock(mu_);
    current_ = std::move(next);
    return generation_.fetch_add(1, std::memory_order_acq_rel) + 1;
  }
  [[nodiscard]] std::uint64_t generation() const {
    return generation_.load(std::memory_order_acquire);
  }
  [[nodiscard]] std::shared_ptr<const AppConfig> current() const {
    std::lock_guard<std::mutex> lock(mu_);
    return current_;
  }
  /// When the generation differs from `seen`: updates `seen` and returns the
  /// snapshot; otherwise nullptr (no lock taken).
  std::shared_ptr<const AppConfig> take_if_newer(std::uint64_t& seen) const {
    if (generation_.load(std::memory_order_acquire) == seen) return nullptr;
    std::lock_guard<std::mutex> lock(mu_);
    seen = generation_.load(std::memory_order_acquire);
    return current_;
  }

 private:
  mutable std::mutex mu_;
  std::shared_ptr<const AppConfig> current_;
  std::atomic<std::uint64_t> generation_{1};
};

}  // namespace twinsight::daemon
