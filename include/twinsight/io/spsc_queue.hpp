// Bounded lock-free single-producer / single-consumer queue where the newest
// item wins: push() never blocks; when the queue holds `capacity` items the
// oldest one is dropped (and counted) to make room.
//
// Design: a ring of `capacity` atomic pointer slots and two monotonically
// increasing 64-bit indices, head_ (next index to consume) and tail_ (next
// index to produce). Only the producer writes slots and tail_. Both sides
// advance head_, with compare-and-swap: the consumer to claim the oldest item,
// the producer to drop it when the ring is full. Whoever wins the CAS for
// index i owns the item at i, so every produced item is counted exactly once,
// either as consumed or as dropped:
//     produced() == consumed() + dropped() + size()      (exactly, when quiescent)
// The consumer loads the slot pointer before its CAS; the producer overwrites
// slot i % capacity (for index i + capacity) only after it has seen head_ > i,
// i.e. after the CAS, so a successful CAS always hands over the right item.
// Items live on the heap (one allocation per push), which makes hand-over a
// pointer exchange whatever T is.
//
// Threading: exactly one producer thread calls push() and close(); exactly one
// consumer thread calls try_pop(), try_pop_latest() and wait_pop(). Counters
// and size() are thread-safe from any thread.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

namespace twinsight::io {

enum class PopResult : std::uint8_t {
  kItem,    ///< `out` holds an item.
  kEmpty,   ///< Nothing queued (try_pop only).
  kClosed,  ///< The producer closed the queue and it is drained.
};

template <typename T>
class SpscQueue {
 public:
  /// `capacity` >= 1 items; throws std::invalid_argument otherwise.
  explicit SpscQueue(std::size_t capacity) : slots_(capacity) {
    if (capacity == 0) throw std::invalid_argument("SpscQueue: capacity must be >= 1");
    for (auto& s : slots_) s.store(nullptr, std::memory_order_relaxed);
  }
  ~SpscQueue() {
    const std::uint64_t h = head_.load();
    const std::uint64_t t = tail_.load();
    for (std::uint64_t i = h; i < t; ++i) delete slot(i).load();
  }
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  /// Producer. Enqueues `item`; drops the oldest queued item when full.
  /// Returns true when an item was dropped to make room. Never blocks
  /// (lock-free apart from the allocation).
  bool push(T item) {
    auto* p = new T(std::move(item));
    const std::uint64_t t = tail_.load(std::memory_order_relaxed);
    bool dropped = false;
    std::uint64_t h = head_.load(std::memory_order_acquire);
    while (t - h >= slots_.size()) {
      // Full: try to drop index h. Failing means the consumer just took it.
      if (head_.compare_exchange_weak(h, h + 1, std::memory_order_acq_rel,
                                      std::memory_order_acquire)) {
        delete slot(h).load(std::memory_order_relaxed);  // only the producer writes slots
        dropped_.fetch_add(1, std::memory_order_relaxed);
        dropped = true;
        h = h + 1;
      }
    }
    slot(t).store(p, std::memory_order_release);
    tail_.store(t + 1, std::memory_order_release);
    produced_.fetch_add(1, std::memory_order_relaxed);
    wake();
    return dropped;
  }

  /// Producer. No more pushes; a waiting consumer returns kClosed once drained.
  void close() {
    closed_.store(true, std::memory_order_release);
    wake();
  }

  /// Consumer. Takes the oldest item.
  PopResult try_pop(T& out) {
    std::uint64_t h = head_.load(std::memory_order_acquire);
    for (;;) {
      const std::uint64_t t = tail_.load(std::memory_order_acquire);
      if (h >= t) {
        return closed_.load(std::memory_order_acquire) && h >= tail_.load() ? PopResult::kClosed
                                                                            : PopResult::kEmpty;
      }
      T* p = slot(h).load(std::memory_order_acquire);
      if (head_.compare_exchange_weak(h, h + 1, std::memory_order_acq_rel,
                                      std::memory_order_acquire)) {
        std::unique_ptr<T> owned(p);
        out = std::move(*owned);
        consumed_.fetch_add(1, std::memory_order_relaxed);
        return PopResult::kItem;
      }
      // h was reloaded by the failed CAS (the producer dropped it): retry.
    }
  }

  /// Consumer. Skips to the newest item: every older queued item is dropped
  /// (counted in dropped()), the newest is returned.
  PopResult try_pop_latest(T& out) {
    for (;;) {
      std::uint64_t h = head_.load(std::memory_order_acquire);
      const std::uint64_t t = tail_.load(std::memory_order_acquire);
      if (t - h <= 1) return try_pop(out);
      // Load before the CAS: once head_ passes h the producer may reuse the slot.
      T* p = slot(h).load(std::memory_order_acquire);
      if (head_.compare_exchange_weak(h, h + 1, std::memory_order_acq_rel,
                                      std::memory_order_acquire)) {
        delete p;
        dropped_.fetch_add(1, std::memory_order_relaxed);
      }
    }
  }

  /// Consumer. Blocks (futex wait, no spinning) until an item arrives or the
  /// queue is closed and drained. `latest` selects try_pop_latest semantics.
  PopResult wait_pop(T& out, bool latest = false) {
    for (;;) {
      const std::uint32_t seen = signal_.load(std::memory_order_acquire);
      const PopResult r = latest ? try_pop_latest(out) : try_pop(out);
      if (r != PopResult::kEmpty) return r;
      signal_.wait(seen, std::memory_order_acquire);
    }
  }

  [[nodiscard]] std::size_t capacity() const { return slots_.size(); }
  /// Items queued now (a snapshot).
  [[nodiscard]] std::size_t size() const {
    const std::uint64_t h = head_.load(std::memory_order_acquire);
    const std::uint64_t t = tail_.load(std::memory_order_acquire);
    return t > h ? static_cast<std::size_t>(t - h) : 0;
  }
  [[nodiscard]] std::uint64_t produced() const { return produced_.load(); }
  [[nodiscard]] std::uint64_t consumed() const { return consumed_.load(); }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(); }
  [[nodiscard]] bool closed() const { return closed_.load(); }

 private:
  std::atomic<T*>& slot(std::uint64_t i) { return slots_[i % slots_.size()]; }
  void wake() {
    signal_.fetch_add(1, std::memory_order_acq_rel);
    signal_.notify_one();
  }

  std::vector<std::atomic<T*>> slots_;
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  alignas(64) std::atomic<std::uint64_t> produced_{0};
  std::atomic<std::uint64_t> consumed_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint32_t> signal_{0};
  std::atomic<bool> closed_{false};
};

}  // namespace twinsight::io
