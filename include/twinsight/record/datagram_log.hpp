// datagrams.jsonl of a recording (docs/recording.md): every heading datagram
// the daemon received, one JSON object per line, in arrival order, in the
// style of the NimbRo captures (tests/data/nimbro/*.jsonl, so `twinsight
// nimbro-dump` reads it too):
//   {"t_recv_ns":1000033333,"t_recv":1.000033333,"src":"127.0.0.1","src_port":17101,
//    "robot":1,"len":212,"hex":"0000..."}
// t_recv_ns: arrival, the daemon's CLOCK_MONOTONIC (the clock of frames.csv);
// robot: the team id the receiver matched the sender to (-1: unknown sender).
//
// decode_datagrams() runs the lines through the real NimbRo path (one
// net::Reassembler per robot, then net::deserialize of RobotHeading), giving
// the headings the daemon's receiver would have handed to its HeadingStore,
// stamped with the arrival time of each message's completing datagram.
// Written and read with nlohmann::json. Pure functions; reading throws std::runtime_error
// naming the file only when it cannot be opened; bad lines are counted (offline).
// Thread-compatible.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "twinsight/core/time.hpp"
#include "twinsight/dataset/sequence.hpp"
#include "twinsight/net/capture.hpp"
#include "twinsight/net/reassembler.hpp"

namespace twinsight::record {

inline constexpr const char* kDatagramLogName = "datagrams.jsonl";

/// One received datagram.
struct DatagramRecord {
  TimeNs recv_ns = 0;
  std::string src_address;  ///< IP literal.
  int src_port = 0;
  int robot_id = -1;        ///< -1: the receiver did not know the sender.
  std::vector<std::uint8_t> bytes;
};

/// The JSONL line (no newline): keys in the order above, t_recv the nearest double to
/// recv_ns / 1e9 (at most 9 decimals).
std::string format_datagram_line(TimeNs recv_ns, const std::string& src_address, int src_port,
                                 int robot_id, std::span<const std::uint8_t> bytes);
/// Parses one line; nullopt (and `*error` naming the field, when given) when it is no JSON
/// object, t_recv_ns or hex is missing or malformed, or src, src_port or robot is present but
/// malformed. A line without "robot" gets robot_id -1.
std::optional<DatagramRecord> parse_datagram_line(std::string_view line,
                                                  std::string* error = nullptr);

struct DatagramLog {
  std::vector<DatagramRecord> datagrams;  ///< In file order.
  int bad_lines = 0;                      ///< Non-empty lines that did not parse.
  net::JsonlErrors errors;                ///< "FILE:LINE: what" of the first bad lines.
};
/// Throws std::runtime_error naming the file when it cannot be opened.
DatagramLog read_datagram_log(const std::string& path);

struct DecodeCounters {
  int datagrams = 0;
  int unknown_sender = 0;   ///< robot -1 (and no mapping given).
  int messages = 0;         ///< Complete, valid RobotHeading messages.
  int dropped = 0;          ///< Reassembler outcomes other than pending/complete.
  int bad_message = 0;      ///< Complete, but not a valid RobotHeading.
  int bad_lines = 0;        ///< Lines of the file that did not parse (load_datagram_headings).
};

/// Decodes datagrams (in the given order) into headings: robot_id, recv_stamp_ns (arrival of
/// the completing datagram), sender_stamp_ns, heading_rad; send_stamp_ns = recv_stamp_ns.
std::vector<dataset::HeadingRecord> decode_datagrams(const std::vector<DatagramRecord>& log,
                                                     const net::ReassemblerConfig& reassembly,
                                                     DecodeCounters* counters = nullptr);

/// When `dir` has no headings.csv but a datagrams.jsonl, fills seq.headings from it
/// (decode_datagrams) and returns true; otherwise leaves `seq` alone and returns false. Bad
/// lines are skipped, counted in counters->bad_lines and logged (spdlog warning, the first
/// one's file, line and field).
bool load_datagram_headings(const std::string& dir, dataset::Sequence& seq,
                            const net::ReassemblerConfig& reassembly = {},
                            DecodeCounters* counters = nullptr);

}  // namespace twinsight::record
