// A single-slot mailbox between one producer and one consumer thread where the
// newest item wins: the producer never waits for the consumer (only for a
// swap under a mutex the consumer also holds for a swap), and an item the
// consumer has not taken yet is replaced.
//
// Three T objects rotate (producer's back buffer, the slot, the consumer's
// buffer), so large members (a cv::Mat) are reused instead of reallocated:
// the producer fills its back buffer without the lock, then swaps it in. The
// consumer must not keep references into a taken item's buffers beyond its
// next take() (they are handed back to the producer for reuse).
//
// Thread-safe for one producer thread (publish) and one consumer thread (take).
#pragma once
#include <cstdint>
#include <mutex>
#include <utility>

namespace twinsight::liveview {

enum class PublishResult : std::uint8_t {
  kStored,    ///< The slot was empty.
  kReplaced,  ///< An item the consumer had not taken was replaced (dropped).
};

template <typename T>
class LatestSlot {
 public:
  /// Producer: `fill(T&)` overwrites the back buffer (holding the producer's
  /// previous contents), which then becomes the slot's item.
  template <typename Fill>
  PublishResult publish(Fill&& fill) {
    fill(back_);
    std::lock_guard<std::mutex> lock(mutex_);
    using std::swap;
    swap(back_, slot_);
    const bool replaced = full_;
    full_ = true;
    return replaced ? PublishResult::kReplaced : PublishResult::kStored;
  }

  /// Consumer: moves the newest item into `out` (its old contents go back to
  /// the producer for reuse). False when there is no new item.
  bool take(T& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!full_) return false;
    using std::swap;
    swap(out, slot_);
    full_ = false;
    return true;
  }

 private:
  std::mutex mutex_;
  T back_{};  // producer only
  T slot_{};  // under mutex_
  bool full_ = false;
};

}  // namespace twinsight::liveview
