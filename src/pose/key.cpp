#include "twinsight/pose/key.hpp"

#include <fcntl.h>
#include <openssl/crypto.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "twinsight/pose/pose_wire.hpp"

namespace twinsight::pose {
namespace {

std::string mode_text(mode_t mode) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(mode & 07777));
  return buf;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

/// Closes the descriptor on every path.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

TeamKey::TeamKey(TeamKey&& other) noexcept : bytes_(std::move(other.bytes_)) { other.wipe(); }

TeamKey& TeamKey::operator=(const TeamKey& other) {
  if (this != &other) {
    wipe();
    bytes_ = other.bytes_;
  }
  return *this;
}

TeamKey& TeamKey::operator=(TeamKey&& other) noexcept {
  if (this != &other) {
    wipe();
    bytes_ = std::move(other.bytes_);
    other.wipe();
  }
  return *this;
}

TeamKey::~TeamKey() { wipe(); }

void TeamKey::wipe() {
  if (!bytes_.empty()) OPENSSL_cleanse(bytes_.data(), bytes_.size());
  bytes_.clear();
}

TeamKey parse_team_key(const std::string& contents, const std::string& name) {
  std::size_t b = 0;
  std::size_t e = contents.size();
  while (b < e && is_space(contents[b])) ++b;
  while (e > b && is_space(contents[e - 1])) --e;
  bool hex = e > b;
  for (std::size_t i = b; hex && i < e; ++i) hex = hex_value(contents[i]) >= 0;
  if (hex && (e - b) % 2 != 0) {
    throw KeyError("key file '" + name + "': hex key has an odd number of hex digits (" +
                   std::to_string(e - b) + ")");
  }
  std::vector<std::uint8_t> bytes;
  if (hex) {
    bytes.reserve((e - b) / 2);
    for (std::size_t i = b; i < e; i += 2) {
      bytes.push_back(
          static_cast<std::uint8_t>(hex_value(contents[i]) * 16 + hex_value(contents[i + 1])));
    }
  } else {
    bytes.assign(contents.begin(), contents.end());
  }
  const std::string kind = hex ? "hex key" : "raw key";
  if (bytes.size() < kMinKeySize) {
    const std::size_t n = bytes.size();
    OPENSSL_cleanse(bytes.data(), bytes.size());
    throw KeyError("key file '" + name + "': " + kind + " has " + std::to_string(n) +
                   " bytes, expected at least " + std::to_string(kMinKeySize) +
                   " (e.g. 32 random bytes as 64 hex digits: openssl rand -hex 32 > " + name + ")");
  }
  if (bytes.size() > kMaxKeySize) {
    const std::size_t n = bytes.size();
    OPENSSL_cleanse(bytes.data(), bytes.size());
    throw KeyError("key file '" + name + "': " + kind + " has " + std::to_string(n) +
                   " bytes, expected at most " + std::to_string(kMaxKeySize));
  }
  return TeamKey(std::move(bytes));
}

TeamKey load_team_key(const std::string& path) {
  if (path.empty()) throw KeyError("key file: no path given (pose key_file)");
  Fd fd;
  fd.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
  if (fd.fd < 0) {
    throw KeyError("key file '" + path + "': cannot open: " + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd.fd, &st) != 0) {
    throw KeyError("key file '" + path + "': cannot stat: " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) throw KeyError("key file '" + path + "': not a regular file");
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    throw KeyError("key file '" + path + "' has mode " + mode_text(st.st_mode) +
                   ": it must not be accessible by group or others (run: chmod 600 " + path + ")");
  }
  // Hex text of kMaxKeySize bytes plus some whitespace is the largest acceptable file.
  const std::size_t limit = 2 * kMaxKeySize + 64;
  if (static_cast<std::uint64_t>(st.st_size) > limit) {
    throw KeyError("key file '" + path + "': " + std::to_string(st.st_size) +
                   " bytes, too large for a key (at most " + std::to_string(limit) + ")");
  }
  std::string contents(limit + 1, '\0');
  std::size_t got = 0;
  while (got < contents.size()) {
    const ssize_t n = ::read(fd.fd, contents.data() + got, contents.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      OPENSSL_cleanse(contents.data(), contents.size());
      throw KeyError("key file '" + path + "': cannot read: " + std::strerror(errno));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > limit) {
    OPENSSL_cleanse(contents.data(), contents.size());
    throw KeyError("key file '" + path + "': too large for a key (at most " +
                   std::to_string(limit) + " bytes)");
  }
  contents.resize(got);
  try {
    TeamKey key = parse_team_key(contents, path);
    OPENSSL_cleanse(contents.data(), contents.size());
    return key;
  } catch (...) {
    OPENSSL_cleanse(contents.data(), contents.size());
    throw;
  }
}

}  // namespace twinsight::pose
