#include "twinsight/record/datagram_log.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "twinsight/net/capture.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace twinsight::record {
namespace {

DatagramRecord record_of(const nlohmann::json& object) {
  DatagramRecord r;
  r.recv_ns = net::int_field(object, "t_recv_ns", std::numeric_limits<TimeNs>::min(),
                             std::numeric_limits<TimeNs>::max());
  r.bytes = net::hex_field(object, "hex");
  if (net::has_field(object, "src")) r.src_address = net::string_field(object, "src");
  if (net::has_field(object, "src_port")) {
    r.src_port = static_cast<int>(net::int_field(object, "src_port", 0, 65535));
  }
  if (net::has_field(object, "robot")) {
    r.robot_id =
        static_cast<int>(net::int_field(object, "robot", -1, std::numeric_limits<int>::max()));
  }
  return r;
}

std::string hex_encode(std::span<const std::uint8_t> bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * bytes.size());
  for (const std::uint8_t b : bytes) {
    hex.push_back(kHex[b >> 4]);
    hex.push_back(kHex[b & 0xF]);
  }
  return hex;
}

}  // namespace

std::string format_datagram_line(TimeNs recv_ns, const std::string& src_address, int src_port,
                                 int robot_id, std::span<const std::uint8_t> bytes) {
  nlohmann::ordered_json j;
  j["t_recv_ns"] = recv_ns;
  j["t_recv"] = static_cast<double>(recv_ns) / 1e9;  // the nearest double to the 9 decimals
  j["src"] = src_address;
  j["src_port"] = src_port;
  j["robot"] = robot_id;
  j["len"] = bytes.size();
  j["hex"] = hex_encode(bytes);
  return j.dump();
}

std::optional<DatagramRecord> parse_datagram_line(std::string_view line, std::string* error) {
  try {
    const nlohmann::json object = nlohmann::json::parse(line);
    if (!object.is_object()) throw std::runtime_error("not a JSON object");
    return record_of(object);
  } catch (const std::exception& e) {
    if (error != nullptr) *error = e.what();
    return std::nullopt;
  }
}

DatagramLog read_datagram_log(const std::string& path) {
  DatagramLog log;
  net::read_jsonl(
      path, "datagram log",
      [&log](int, const nlohmann::json& object) { log.datagrams.push_back(record_of(object)); },
      log.errors);
  log.bad_lines = log.errors.count;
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
  if (log.bad_lines > 0) {
    spdlog::warn("{}: {} bad lines skipped; first: {}", path, log.bad_lines,
                 log.errors.messages.front());
  }
  seq.headings = decode_datagrams(log.datagrams, reassembly, counters);
  if (counters != nullptr) counters->bad_lines = log.bad_lines;
  return true;
}

}  // namespace twinsight::record
