// A tiny blocking HTTP/1.1 client over a real loopback TCP socket, for tests:
// every read has a receive timeout, so a misbehaving server fails the test
// instead of hanging it.
#pragma once
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace twinsight::liveview::testing {

class TcpClient {
 public:
  /// Connects to 127.0.0.1:port; `rcvbuf_bytes` > 0 shrinks the receive buffer.
  explicit TcpClient(int port, double timeout_s = 10.0, int rcvbuf_bytes = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (rcvbuf_bytes > 0) {
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes, sizeof rcvbuf_bytes);
    }
    timeval tv{};
    tv.tv_sec = static_cast<time_t>(timeout_s);
    tv.tv_usec = static_cast<suseconds_t>((timeout_s - static_cast<double>(tv.tv_sec)) * 1e6);
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~TcpClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  TcpClient(const TcpClient&) = delete;
  TcpClient& operator=(const TcpClient&) = delete;

  [[nodiscard]] bool connected() const { return connected_; }
  bool send_all(const std::string& s) {
    std::size_t off = 0;
    while (off < s.size()) {
      const ssize_t n = ::send(fd_, s.data() + off, s.size() - off, MSG_NOSIGNAL);
      if (n <= 0) return false;
      off += static_cast<std::size_t>(n);
    }
    return true;
  }
  /// Appends what arrives to buf(); false on EOF, error or timeout.
  bool read_some() {
    char tmp[65536];
    const ssize_t n = ::recv(fd_, tmp, sizeof tmp, 0);
    if (n <= 0) return false;
    buf_.append(tmp, static_cast<std::size_t>(n));
    return true;
  }
  /// Reads until `needle` is in buf() after `from`; its offset or npos.
  std::size_t read_until(const std::string& needle, std::size_t from = 0) {
    for (;;) {
      const std::size_t at = buf_.find(needle, from);
      if (at != std::string::npos) return at;
      if (!read_some()) return std::string::npos;
    }
  }
  bool read_bytes(std::size_t n) {
    while (buf_.size() < n) {
      if (!read_some()) return false;
    }
    return true;
  }
  void read_to_eof() {
    while (read_some()) {
    }
  }
  std::string& buf() { return buf_; }

 private:
  int fd_ = -1;
  bool connected_ = false;
  std::string buf_;
};

struct Response {
  int status = 0;
  std::map<std::string, std::string> headers;  ///< Lower-case names.
  std::string body;
};

/// Parses "HTTP/1.1 200 OK\r\nName: v\r\n...\r\n\r\n" at the start of `s`;
/// returns the header length (0 when incomplete).
inline std::size_t parse_head(const std::string& s, Response& r) {
  const std::size_t end = s.find("\r\n\r\n");
  if (end == std::string::npos) return 0;
  r.status = std::atoi(s.substr(9, 3).c_str());
  std::size_t pos = s.find("\r\n") + 2;
  while (pos < end) {
    const std::size_t eol = s.find("\r\n", pos);
    const std::string line = s.substr(pos, eol - pos);
    const std::size_t colon = line.find(':');
    if (colon != std::string::npos) {
      std::string name = line.substr(0, colon);
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      std::string v = line.substr(colon + 1);
      while (!v.empty() && v.front() == ' ') v.erase(0, 1);
      r.headers[name] = v;
    }
    pos = eol + 2;
  }
  return end + 4;
}

/// One request with Connection: close; the whole response (body until EOF).
inline std::optional<Response> raw_request(int port, const std::string& request) {
  TcpClient c(port);
  if (!c.connected() || !c.send_all(request)) return std::nullopt;
  c.read_to_eof();
  Response r;
  const std::size_t head = parse_head(c.buf(), r);
  if (head == 0) return std::nullopt;
  r.body = c.buf().substr(head);
  return r;
}

inline std::optional<Response> get(int port, const std::string& path) {
  return raw_request(port,
                     "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
}

/// A /stream.mjpg reader: the response head, then one JPEG part at a time.
class StreamReader {
 public:
  StreamReader(int port, int rcvbuf_bytes = 0) : c_(port, 10.0, rcvbuf_bytes) {}
  bool open(const std::string& path = "/stream.mjpg") {
    if (!c_.connected() || !c_.send_all("GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")) {
      return false;
    }
    if (c_.read_until("\r\n\r\n") == std::string::npos) return false;
    pos_ = parse_head(c_.buf(), head_);
    return pos_ > 0;
  }
  [[nodiscard]] const Response& head() const { return head_; }
  /// The next part's bytes and its X-Frame-Seq; nullopt on EOF/timeout/garbage.
  std::optional<std::pair<std::string, long long>> next_part(const std::string& boundary) {
    const std::string delim = "--" + boundary + "\r\n";
    const std::size_t at = c_.read_until(delim, pos_);
    if (at != pos_) return std::nullopt;  // garbage between parts
    const std::size_t hend = c_.read_until("\r\n\r\n", at);
    if (hend == std::string::npos) return std::nullopt;
    Response part;
    part.status = 200;
    const std::string hs =
        "HTTP/1.1 200 X\r\n" + c_.buf().substr(at + delim.size(), hend + 4 - at - delim.size());
    parse_head(hs, part);
    const auto len_it = part.headers.find("content-length");
    if (len_it == part.headers.end()) return std::nullopt;
    const std::size_t len = std::strtoull(len_it->second.c_str(), nullptr, 10);
    const std::size_t body = hend + 4;
    if (!c_.read_bytes(body + len + 2)) return std::nullopt;
    if (c_.buf().compare(body + len, 2, "\r\n") != 0) return std::nullopt;
    pos_ = body + len + 2;
    const auto seq_it = part.headers.find("x-frame-seq");
    const long long seq = seq_it == part.headers.end() ? -1 : std::atoll(seq_it->second.c_str());
    return std::make_pair(c_.buf().substr(body, len), seq);
  }

 private:
  TcpClient c_;
  Response head_;
  std::size_t pos_ = 0;
};

}  // namespace twinsight::liveview::testing
