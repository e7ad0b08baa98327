// `twinsight nimbro-dump FILE.jsonl`: decodes a NimbRo v1 capture (one JSON object per line;
// only its "hex" datagram, plus "t_recv" seconds when present) and prints every reassembled
// message, RobotHeading and JointState fields decoded, then the reassembly counters (--json:
// the same as one JSON object).
#include <cinttypes>
#include <cstdio>
#include <string>
#include <vector>

#include "twinsight/net/capture.hpp"
#include "twinsight/net/joint_state.hpp"
#include "twinsight/net/reassembler.hpp"
#include "twinsight/net/robot_heading.hpp"
#include "twinsight/tools/cli.hpp"
#include "twinsight/tools/figures.hpp"

namespace twinsight::tools {
namespace {

using Json = nlohmann::ordered_json;

struct DumpArgs {
  std::string file;
  bool quiet = false;
  bool json = false;
};

/// A message's JointState fields, or why it is bad; printed as " seq=.. stamp=.. frame_id=..
/// joints=N name=0.100000 ..." (positions by name) in text mode.
void joint_state_fields(const std::vector<std::uint8_t>& payload, bool print, Json& j) {
  net::JointStateMsg js;
  const net::JointStateResult r = net::deserialize(payload, js);
  if (r != net::JointStateResult::kOk) {
    if (print) std::printf(" bad JointState: %s", net::to_string(r));
    j["error"] = std::string("bad JointState: ") + net::to_string(r);
    return;
  }
  if (print) {
    std::printf(" seq=%u stamp=%u.%09u frame_id=%s joints=%zu", js.seq, js.stamp_sec,
                js.stamp_nsec, js.frame_id.c_str(), js.name.size());
  }
  j.update(Json{{"seq", js.seq}, {"stamp_sec", js.stamp_sec}, {"stamp_nsec", js.stamp_nsec},
                {"frame_id", js.frame_id}, {"joints", Json::object()}});
  for (std::size_t i = 0; i < js.name.size() && i < js.position.size(); ++i) {
    if (print) std::printf(" %s=%.6f", js.name[i].c_str(), js.position[i]);
    j["joints"][js.name[i]] = js.position[i];
  }
}

/// A message's RobotHeading fields, or why it is bad; true when it decoded.
bool robot_heading_fields(const std::vector<std::uint8_t>& payload, bool print, Json& j) {
  net::RobotHeadingMsg h;
  const net::RobotHeadingResult hr = net::deserialize(payload, h);
  if (hr != net::RobotHeadingResult::kOk) {
    if (print) std::printf(" bad RobotHeading: %s", net::to_string(hr));
    j["error"] = std::string("bad RobotHeading: ") + net::to_string(hr);
    return false;
  }
  if (print) {
    std::printf(" stamp=%u.%09u heading=%.6f q=(%.6f,%.6f,%.6f,%.6f) fyaw=%.6f", h.stamp_sec,
                h.stamp_nsec, static_cast<double>(h.heading), h.orientation_pr[0],
                h.orientation_pr[1], h.orientation_pr[2], h.orientation_pr[3],
                static_cast<double>(h.fyaw_pr));
  }
  j.update(Json{{"stamp_sec", h.stamp_sec}, {"stamp_nsec", h.stamp_nsec},
                {"heading", h.heading},
                {"orientation", {h.orientation_pr[0], h.orientation_pr[1], h.orientation_pr[2],
                                 h.orientation_pr[3]}},
                {"fyaw", h.fyaw_pr}});
  return true;
}

/// One complete message: its line (text, not quiet) or JSON object; true for a RobotHeading.
bool dump_message(const net::CaptureDatagram& d, const net::CompletedMessage& m, bool print,
                  Json& j) {
  if (print) {
    std::printf("t=%.6f msg_id=%u counter=%u topic=%s type=%s flags=%u bytes=%zu", d.t_recv_s,
                m.msg_id, m.topic_msg_counter, m.topic.c_str(), m.type.c_str(), m.flags,
                m.payload.size());
  }
  j = Json{{"t_recv_s", d.t_recv_s}, {"msg_id", m.msg_id},   {"counter", m.topic_msg_counter},
           {"topic", m.topic},       {"type", m.type},       {"flags", m.flags},
           {"bytes", m.payload.size()}};
  bool heading = false;
  if (m.type == net::kRobotHeadingType) {
    heading = robot_heading_fields(m.payload, print, j);
  } else if (m.type == net::kJointStateType) {
    joint_state_fields(m.payload, print, j);
  }
  if (print) std::printf("\n");
  return heading;
}

/// The reassembly counters.
Json counters_json(const DumpArgs& a, const net::CaptureFile& cap, const net::Reassembler& reasm,
                   std::uint64_t headings) {
  const net::ReassemblerCounters& c = reasm.counters();
  return {{"file", a.file},
          {"lines_skipped", cap.skipped_lines},
          {"datagrams", c.datagrams},
          {"reassembled", c.reassembled},
          {"robot_headings", headings},
          {"pending_left", reasm.pending()},
          {"bad_header", c.bad_header},
          {"unknown_topic", c.unknown_topic},
          {"bad_type", c.bad_type},
          {"dropped_duplicate", c.dropped_duplicate},
          {"dropped_rejected", c.dropped_rejected},
          {"bad_fragment", c.bad_fragment},
          {"too_large", c.too_large},
          {"bad_payload", c.bad_payload},
          {"dropped_repeated_counter", c.dropped_repeated_counter},
          {"dropped_stale_counter", c.dropped_stale_counter},
          {"dropped_incomplete_evicted", c.dropped_incomplete_evicted},
          {"counter_resets", c.counter_resets}};
}

void print_counters(const DumpArgs& a, const net::CaptureFile& cap, const net::Reassembler& reasm,
                    std::uint64_t headings) {
  const net::ReassemblerCounters& c = reasm.counters();
  std::printf(
      "file=%s lines_skipped=%d datagrams=%" PRIu64 " reassembled=%" PRIu64
      " robot_headings=%" PRIu64 " pending_left=%zu\n"
      "bad_header=%" PRIu64 " unknown_topic=%" PRIu64 " bad_type=%" PRIu64
      " dropped_duplicate=%" PRIu64 " dropped_rejected=%" PRIu64 " bad_fragment=%" PRIu64
      " too_large=%" PRIu64 " bad_payload=%" PRIu64 " dropped_repeated_counter=%" PRIu64
      " dropped_stale_counter=%" PRIu64 " dropped_incomplete_evicted=%" PRIu64
      " counter_resets=%" PRIu64 "\n",
      a.file.c_str(), cap.skipped_lines, c.datagrams, c.reassembled, headings, reasm.pending(),
      c.bad_header, c.unknown_topic, c.bad_type, c.dropped_duplicate, c.dropped_rejected,
      c.bad_fragment, c.too_large, c.bad_payload, c.dropped_repeated_counter,
      c.dropped_stale_counter, c.dropped_incomplete_evicted, c.counter_resets);
}

void dump(const DumpArgs& a, const net::CaptureFile& cap) {
  net::Reassembler reasm;  // every topic
  std::uint64_t headings = 0;
  const bool print = !a.quiet && !a.json;
  Json messages = Json::array();
  for (const net::CaptureDatagram& d : cap.datagrams) {
    net::CompletedMessage m;
    const net::PushResult r = reasm.push(d.bytes, from_seconds(d.t_recv_s), m);
    if (r == net::PushResult::kPending) continue;
    if (r != net::PushResult::kComplete) {
      if (print) std::printf("line %d: %s\n", d.line, net::to_string(r));
      if (a.json && !a.quiet) messages.push_back({{"line", d.line}, {"error", net::to_string(r)}});
      continue;
    }
    if (a.quiet) {
      if (m.type == net::kRobotHeadingType) ++headings;
      continue;
    }
    Json j;
    if (dump_message(d, m, print, j)) ++headings;
    messages.push_back(std::move(j));
  }
  if (!a.json) return print_counters(a, cap, reasm, headings);
  Json out = counters_json(a, cap, reasm, headings);
  if (!a.quiet) out["messages"] = std::move(messages);
  print_json(out);
}

}  // namespace

int cmd_nimbro_dump(int argc, char** argv) {
  Command app{
      "Reassembles the NimbRo topic transport v1 datagrams of a capture file (one JSON\n"
      "object per line; its \"hex\" field is the datagram, \"t_recv\" its receive time in\n"
      "seconds) and prints each message, then the counters.",
      "twinsight nimbro-dump"};
  DumpArgs a;
  app.add_option("FILE", a.file, "capture file")->required()->type_name("FILE.jsonl");
  app.add_flag("--quiet", a.quiet, "counters only");
  app.add_flag("--json", a.json, "print one JSON object: the counters and the messages");
  if (const auto rc = app.read(argc, argv)) return *rc;
  net::CaptureFile cap;
  try {
    cap = net::read_capture_file(a.file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nimbro-dump: %s\n", e.what());
    return 1;
  }
  dump(a, cap);
  return 0;
}

}  // namespace twinsight::tools
