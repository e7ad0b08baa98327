// Who may use the live view: every request must carry the server's access token when it has
// one. A server bound to a loopback address needs none (only this machine reaches it); bound
// beyond loopback it always has one: live_view.access_token, or one generated at start (and
// logged by the daemon). A request carries the token as the query parameter `token=` or as
// `Authorization: Bearer <token>`. Pure functions; thread-compatible.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace twinsight::liveview {

enum class BindScope : std::uint8_t {
  kLoopback,        ///< 127.0.0.0/8, ::1 (or ::ffff:127.x.y.z): this machine only.
  kBeyondLoopback,  ///< Any other address, the wildcards 0.0.0.0 and :: included.
};
/// The scope of a bind address literal; one that does not parse is kBeyondLoopback.
BindScope bind_scope(const std::string& address);

enum class TokenSource : std::uint8_t {
  kNone,        ///< Loopback, none configured: open.
  kConfigured,  ///< live_view.access_token.
  kGenerated,   ///< Beyond loopback, none configured: drawn at start.
};

/// The token a server uses and where it came from.
struct AccessToken {
  std::string token;  ///< Empty: every request is allowed.
  TokenSource source = TokenSource::kNone;
};

/// The configured token if any; else, beyond loopback, a generated one; else none.
AccessToken resolve_access_token(const std::string& configured, BindScope scope);

/// 32 lower-case hex digits (128 bits) from std::random_device.
std::string generate_token();

/// 16 to 128 characters, each of A-Z a-z 0-9 . _ ~ - (safe in a URL as it is).
bool is_valid_token(std::string_view token);

/// The token a request presents: the `token` query parameter of `target` ("/x?token=T&y=1"),
/// else the credentials of an "Authorization: Bearer T" header value; nullopt when neither.
std::optional<std::string> presented_token(std::string_view target, std::string_view authorization);

enum class AccessVerdict : std::uint8_t {
  kAllowed,       ///< No token needed, or the right one presented.
  kMissingToken,  ///< A token is needed and none was presented.
  kWrongToken,    ///< A token was presented and it is not the server's.
};
const char* to_string(AccessVerdict v);

/// kAllowed when `expected` is empty or equals `presented` (compared in time independent of
/// where they differ).
AccessVerdict check_access(const std::string& expected,
                           const std::optional<std::string>& presented);

}  // namespace twinsight::liveview
