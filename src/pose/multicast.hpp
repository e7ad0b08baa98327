// Private helpers shared by the pose sender and receiver: address parsing with clear errors.
#pragma once
#include <boost/asio/ip/address_v4.hpp>
#include <optional>
#include <string>

namespace twinsight::pose::detail {

/// The IPv4 multicast address in `text`, or nullopt (and `error` says why, naming `what`).
std::optional<boost::asio::ip::address_v4> parse_group(const std::string& text,
                                                       const std::string& what, std::string& error);
/// The IPv4 unicast interface address in `text` ("" = any), or nullopt with `error`.
std::optional<boost::asio::ip::address_v4> parse_interface(const std::string& text,
                                                           const std::string& what,
                                                           std::string& error);

}  // namespace twinsight::pose::detail
