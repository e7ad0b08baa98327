// Helpers for black-box tests: a child process with captured output, and status-line parsing.
#pragma once
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace twinsight::blackbox {

using Clock = std::chrono::steady_clock;

/// A child process with stdout+stderr captured through a pipe.
class Proc {
 public:
  explicit Proc(std::vector<std::string> args,
                std::vector<std::pair<std::string, std::string>> env = {}) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], 1);
      ::dup2(fds[1], 2);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::unsetenv("NOTIFY_SOCKET");
      ::unsetenv("WATCHDOG_USEC");
      ::setenv("TSAN_OPTIONS", "suppressions=" TWINSIGHT_SOURCE_DIR "/tests/blackbox/tsan.supp", 1);
      for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
      ::execvp(argv[0], argv.data());  // absolute paths, or a program on PATH
      std::perror("execvp");
      ::_exit(127);
    }
    ::close(fds[1]);
    fd_ = fds[0];
  }
  ~Proc() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
    if (fd_ >= 0) ::close(fd_);
  }
  Proc(const Proc&) = delete;
  Proc& operator=(const Proc&) = delete;

  /// Reads output until `needle` appears at or after `from` (an offset into output()); returns
  /// its offset, or npos on timeout/EOF.
  std::size_t wait_for(const std::string& needle, double timeout_s, std::size_t from = 0) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      const std::size_t at = out_.find(needle, from);
      if (at != std::string::npos) return at;
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0 || !read_some(static_cast<int>(left.count()))) return std::string::npos;
    }
  }
  /// Reads whatever output arrives for `seconds`.
  void pump(double seconds) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < deadline) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (!read_some(static_cast<int>(std::max<long long>(1, left.count())))) break;
    }
  }
  /// Waits for the exit; returns the exit code, or -1 on timeout, -2 if killed by a signal.
  int wait_exit(double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < deadline) {
      int st = 0;
      const pid_t r = ::waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        exited_ = true;
        while (read_some(0)) {
        }
        return WIFEXITED(st) ? WEXITSTATUS(st) : -2;
      }
      (void)read_some(10);
    }
    return -1;
  }
  void signal(int sig) { ::kill(pid_, sig); }
  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] const std::string& output() const { return out_; }

 private:
  bool read_some(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return timeout_ms > 0 ? !eof_ : false;
    char buf[4096];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n <= 0) {
      eof_ = true;
      if (timeout_ms > 0) ::usleep(static_cast<useconds_t>(timeout_ms) * 1000);
      return false;
    }
    out_.append(buf, static_cast<std::size_t>(n));
    return true;
  }
  pid_t pid_ = -1;
  int fd_ = -1;
  bool exited_ = false;
  bool eof_ = false;
  std::string out_;
};

/// The status lines ("status: ...") in `text`, in order.
inline std::vector<std::string> status_lines(const std::string& text, std::size_t from = 0) {
  std::vector<std::string> lines;
  for (std::size_t at = text.find("status: src=", from); at != std::string::npos;
       at = text.find("status: src=", at + 1)) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) break;  // not complete yet
    lines.push_back(text.substr(at, end - at));
  }
  return lines;
}

/// The number after `key` (e.g. "fps_out=", "unknown_sender=") in `line`; -1 when absent.
inline double field(const std::string& line, const std::string& key) {
  const std::size_t at = line.find(key);
  if (at == std::string::npos) return -1.0;
  return std::strtod(line.c_str() + at + key.size(), nullptr);
}

/// A port for this test process: base + pid-derived offset (parallel test processes differ).
inline int test_port(int base, int slot) {
  return base + static_cast<int>(::getpid() % 400) * 8 + slot;
}

}  // namespace twinsight::blackbox
