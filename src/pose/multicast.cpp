#include "multicast.hpp"

#include <boost/system/error_code.hpp>

namespace twinsight::pose::detail {

std::optional<boost::asio::ip::address_v4> parse_group(const std::string& text,
                                                       const std::string& what,
                                                       std::string& error) {
  boost::system::error_code ec;
  const auto a = boost::asio::ip::make_address_v4(text, ec);
  if (ec || !a.is_multicast()) {
    error = what + ": '" + text + "' is not an IPv4 multicast address (224.0.0.0/4, e.g. " +
            "239.255.43.21)";
    return std::nullopt;
  }
  return a;
}

std::optional<boost::asio::ip::address_v4> parse_interface(const std::string& text,
                                                           const std::string& what,
                                                           std::string& error) {
  if (text.empty()) return boost::asio::ip::address_v4::any();
  boost::system::error_code ec;
  const auto a = boost::asio::ip::make_address_v4(text, ec);
  if (ec || a.is_multicast()) {
    error = what + ": '" + text + "' is not an IPv4 interface address (e.g. 127.0.0.1, or " +
            "empty for the system default)";
    return std::nullopt;
  }
  return a;
}

}  // namespace twinsight::pose::detail
