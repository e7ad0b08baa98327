// Test helpers for the UDP receivers over real loopback sockets.
//
// Threads: a NetworkThread owns an io_context and, once started, the one thread that runs it
// (the daemon's network thread in the tests); io() is handed to the receiver under test before
// start(). wait_for() polls from the test thread.
#pragma once
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <thread>

namespace twinsight::net::testing {

// Runs an io_context on its own thread for one test.
class NetworkThread {
 public:
  NetworkThread() : guard_(boost::asio::make_work_guard(io_)) {}
  /// Starts the thread; call at most once.
  void start() {
    thread_ = std::thread([this] { io_.run(); });
  }
  /// Lets the io_context run out of work (the queued handlers finish), then joins.
  void finish() {
    guard_.reset();
    if (thread_.joinable()) thread_.join();
  }
  /// Stops the io_context (pending handlers are dropped) and joins.
  ~NetworkThread() {
    io_.stop();
    finish();
  }
  NetworkThread(const NetworkThread&) = delete;
  NetworkThread& operator=(const NetworkThread&) = delete;
  boost::asio::io_context& io() { return io_; }

 private:
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> guard_;
  std::thread thread_;
};

// Polls `done` every 10 ms until it holds or 20 s pass (a guard against hangs, not a timing
// check); returns its last value.
template <typename F>
bool wait_for(F done) {
  for (int i = 0; i < 2000; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

}  // namespace twinsight::net::testing
