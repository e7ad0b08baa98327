// Team key for the pose packets' HMAC. Start-up only; thread-compatible.
//
// Key file: either hex text (only hex digits after trimming surrounding whitespace, an even
// number of them, at least 32 = 16 bytes; an odd number is refused) or raw bytes (the whole
// file, at least 16 bytes; anything that is not all hex digits).
// At most 1024 bytes of key. The file must be a regular file with no group/other permission
// bits (mode & 077 == 0, e.g. 0600 or 0400), like ssh's private keys; git does not keep file
// modes, so the mode is checked every time the key is loaded.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace twinsight::pose {

class KeyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::size_t kMaxKeySize = 1024;

/// Key bytes; wiped (OPENSSL_cleanse) when destroyed or overwritten by assignment.
class TeamKey {
 public:
  TeamKey() = default;
  explicit TeamKey(std::vector<std::uint8_t> bytes) : bytes_(std::move(bytes)) {}
  TeamKey(const TeamKey& other) = default;
  TeamKey(TeamKey&& other) noexcept;
  TeamKey& operator=(const TeamKey& other);
  TeamKey& operator=(TeamKey&& other) noexcept;
  ~TeamKey();

  [[nodiscard]] const std::uint8_t* data() const { return bytes_.data(); }
  [[nodiscard]] std::size_t size() const { return bytes_.size(); }
  [[nodiscard]] const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  void wipe();
  std::vector<std::uint8_t> bytes_;
};

/// Interprets key-file contents (hex text or raw, see above). Throws KeyError naming `name`.
TeamKey parse_team_key(const std::string& contents, const std::string& name);

/// Loads the key file at `path`. Throws KeyError, e.g.
///   "key file '/etc/twinsight/team.key' has mode 0644: it must not be accessible by group or
///    others (run: chmod 600 /etc/twinsight/team.key)"
TeamKey load_team_key(const std::string& path);

}  // namespace twinsight::pose
