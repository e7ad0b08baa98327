#include "twinsight/liveview/access.hpp"

#include <boost/asio/ip/address.hpp>
#include <cstdio>
#include <random>

namespace twinsight::liveview {

BindScope bind_scope(const std::string& address) {
  boost::system::error_code ec;
  const boost::asio::ip::address a = boost::asio::ip::make_address(address, ec);
  if (ec) return BindScope::kBeyondLoopback;
  if (a.is_v6() && a.to_v6().is_v4_mapped()) {
    return boost::asio::ip::make_address_v4(boost::asio::ip::v4_mapped, a.to_v6()).is_loopback()
               ? BindScope::kLoopback
               : BindScope::kBeyondLoopback;
  }
  return a.is_loopback() ? BindScope::kLoopback : BindScope::kBeyondLoopback;
}

AccessToken resolve_access_token(const std::string& configured, BindScope scope) {
  if (!configured.empty()) return {configured, TokenSource::kConfigured};
  if (scope == BindScope::kBeyondLoopback) return {generate_token(), TokenSource::kGenerated};
  return {};
}

std::string generate_token() {
  std::random_device rd;
  std::string out;
  char buf[9];
  for (int i = 0; i < 4; ++i) {
    std::snprintf(buf, sizeof buf, "%08x", static_cast<unsigned>(rd()));
    out += buf;
  }
  return out;
}

bool is_valid_token(std::string_view token) {
  if (token.size() < 16 || token.size() > 128) return false;
  for (const char c : token) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '~' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::optional<std::string> presented_token(std::string_view target,
                                           std::string_view authorization) {
  if (const std::size_t q = target.find('?'); q != std::string_view::npos) {
    std::string_view query = target.substr(q + 1);
    while (!query.empty()) {
      const std::size_t amp = query.find('&');
      const std::string_view param = query.substr(0, amp);
      if (param.substr(0, 6) == "token=") return std::string(param.substr(6));
      if (amp == std::string_view::npos) break;
      query.remove_prefix(amp + 1);
    }
  }
  constexpr std::string_view kBearer = "Bearer ";
  if (authorization.substr(0, kBearer.size()) == kBearer) {
    return std::string(authorization.substr(kBearer.size()));
  }
  return std::nullopt;
}

const char* to_string(AccessVerdict v) {
  switch (v) {
    case AccessVerdict::kAllowed:
      return "allowed";
    case AccessVerdict::kMissingToken:
      return "no access token";
    case AccessVerdict::kWrongToken:
      return "wrong access token";
  }
  return "?";
}

AccessVerdict check_access(const std::string& expected,
                           const std::optional<std::string>& presented) {
  if (expected.empty()) return AccessVerdict::kAllowed;
  if (!presented) return AccessVerdict::kMissingToken;
  // Every byte of the expected token is looked at, whatever the presented one holds.
  unsigned diff = presented->size() == expected.size() ? 0U : 1U;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const char p = i < presented->size() ? (*presented)[i] : '\0';
    diff |= static_cast<unsigned>(static_cast<unsigned char>(p ^ expected[i]));
  }
  return diff == 0 ? AccessVerdict::kAllowed : AccessVerdict::kWrongToken;
}

}  // namespace twinsight::liveview
