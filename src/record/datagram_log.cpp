#include "twinsight/record/datagram_log.hpp"

#include <charconv>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "twinsight/net/capture.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace twinsight::record {
namespace {

template <typename T>
std::optional<T> parse_int(std::optional<std::string_view> s) {
  if (!s) return std::nullopt;
  T v{};
  const auto [p, ec] = std::from_chars(s->data(), s->data() + s->size(), v);
  if (ec != std::errc() || p != s->data() + s->size()) return std::nullopt;
  return v;
}

}  // namespace

std::string format_datagram_line(TimeNs recv_ns, const std::string& src_address, int src_port,
                                 int robot_id, std::span<const std::uint8_t> bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  char head[256];
  std::snprintf(head, sizeof head,
                "{\"t_recv_ns\": %" PRId64 ", \"t_recv\": %.9f, \"src\": \"%s\", \"src_port\": %d, "
                "\"robot\": %d, \"len\": %zu, \"hex\": \"",
                static_cast<std::int64_t>(recv_ns), to_seconds(recv_ns), src_address.c_str(),
                src_port, robot_id, bytes.size());
  std::string line = head;
  line.reserve(line.size() + 2 * bytes.size() + 2);
  for (const std::uint8_t b : bytes) {
    line.push_back(kHex[b >> 4]);
    line.push_back(kHex[b & 0xF]);
  }
  line += "\"}";
  return line;
}

std::optional<DatagramRecord> parse_datagram_line(std::string_view line) {
  DatagramRecord r;
  const auto t = parse_int<std::int64_t>(net::json_field(line, "t_recv_ns"));
  const auto hex = net::json_field(line, "hex");
  if (!t || !hex) return std::nullopt;
  auto bytes = net::hex_decode(*hex);
  if (!bytes) return std::nullopt;
  r.recv_ns = *t;
  r.bytes = std::move(*bytes);
  if (const auto src = net::json_field(line, "src")) r.src_address = std::string(*src);
  if (const auto p = parse_int<int>(net::json_field(line, "src_port"))) r.src_port = *p;
  if (const auto id = parse_int<int>(net::json_field(line, "robot"))) r.robot_id = *id;
  return r;
}

DatagramLog read_datagram_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open datagram log");
  DatagramLog log;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (auto r = parse_datagram_line(line)) {
      log.datagrams.push_back(std::move(*r));
    } else {
      ++log.bad_lines;
    }
  }
  return log;
}

std::vector<dataset::HeadingRecord> decode_datagrams(const std::vector<DatagramRecord>& log,
                                                     const net::ReassemblerConfig& reassembly,
                                                     DecodeCounters* counters) {
  const std::vector<net::TopicSpec> topics = {{std::string(net::kRobotHeadingTopic),
                                               std::string(net::kRobotHeadingType),
                                               net::kRobotHeadingMd5}};
  std::map<int, net::Reassembler> per_robot;  // one per sender, as in net::HeadingReceiver
  DecodeCounters c;
  std::vector<dataset::HeadingRecord> out;
  for (const DatagramRecord& d : log) {
    ++c.datagrams;
    if (d.robot_id < 0) {
      ++c.unknown_sender;
      continue;
    }
    auto it = per_robot.find(d.robot_id);
    if (it == per_robot.end()) {
      it = per_robot.emplace(d.robot_id, net::Reassembler(reassembly, topics)).first;
    }
    net::CompletedMessage msg;
    const net::PushResult r = it->second.push(d.bytes, d.recv_ns, msg);
    if (r == net::PushResult::kPending) continue;
    if (r != net::PushResult::kComplete) {
      ++c.dropped;
      continue;
    }
    net::RobotHeadingMsg h;
    if (net::deserialize(msg.payload, h) != net::RobotHeadingResult::kOk) {
      ++c.bad_message;
      continue;
    }
    dataset::HeadingRecord rec;
    rec.robot_id = d.robot_id;
    rec.recv_stamp_ns = msg.last_recv_ns;
    rec.send_stamp_ns = msg.last_recv_ns;  // unknown on the receiving side
    rec.sender_stamp_ns = net::stamp_ns(h);
    rec.heading_rad = static_cast<double>(h.heading);
    out.push_back(rec);
    ++c.messages;
  }
  if (counters != nullptr) *counters = c;
  return out;
}

bool load_datagram_headings(const std::string& dir, dataset::Sequence& seq,
                            const net::ReassemblerConfig& reassembly, DecodeCounters* counters) {
  namespace fs = std::filesystem;
  const std::string path = dir + "/" + kDatagramLogName;
  if (fs::exists(dir + "/headings.csv") || !fs::exists(path)) return false;
  const DatagramLog log = read_datagram_log(path);
  seq.headings = decode_datagrams(log.datagrams, reassembly, counters);
  return true;
}

}  // namespace twinsight::record
