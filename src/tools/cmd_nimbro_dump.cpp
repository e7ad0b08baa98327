// `twinsight nimbro-dump FILE.jsonl`: decodes a NimbRo v1 capture (one JSON object per line;
// only its "hex" datagram, plus "t_recv" seconds when present) and prints every reassembled
// message, RobotHeading and JointState fields decoded, then the reassembly counters.
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "twinsight/net/capture.hpp"
#include "twinsight/net/joint_state.hpp"
#include "twinsight/net/reassembler.hpp"
#include "twinsight/net/robot_heading.hpp"

namespace twinsight::tools {
namespace {

/// " seq=.. stamp=.. frame_id=.. neck_yaw=0.100000,..." (positions by name) or why it is bad.
void print_joint_state(const std::vector<std::uint8_t>& payload) {
  net::JointStateMsg js;
  const net::JointStateResult r = net::deserialize(payload, js);
  if (r != net::JointStateResult::kOk) {
    std::printf(" bad JointState: %s", net::to_string(r));
    return;
  }
  std::printf(" seq=%u stamp=%u.%09u frame_id=%s joints=%zu", js.seq, js.stamp_sec,
              js.stamp_nsec, js.frame_id.c_str(), js.name.size());
  for (std::size_t i = 0; i < js.name.size() && i < js.position.size(); ++i) {
    std::printf(" %s=%.6f", js.name[i].c_str(), js.position[i]);
  }
}

}  // namespace

int cmd_nimbro_dump(int argc, char** argv) {
  bool quiet = false;
  const char* file = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf(
          "usage: twinsight nimbro-dump [--quiet] FILE.jsonl\n"
          "Reassembles the NimbRo topic transport v1 datagrams of a capture file (one JSON\n"
          "object per line; its \"hex\" field is the datagram, \"t_recv\" its receive time in\n"
          "seconds) and prints each message, then the counters. --quiet: counters only.\n");
      return 0;
    }
    if (std::strcmp(argv[i], "--quiet") == 0) {
      quiet = true;
    } else if (file == nullptr) {
      file = argv[i];
    } else {
      std::fprintf(stderr, "nimbro-dump: unexpected argument '%s'\n", argv[i]);
      return 2;
    }
  }
  if (file == nullptr) {
    std::fprintf(stderr, "usage: twinsight nimbro-dump [--quiet] FILE.jsonl\n");
    return 2;
  }
  net::CaptureFile cap;
  try {
    cap = net::read_capture_file(file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nimbro-dump: %s\n", e.what());
    return 1;
  }
  net::Reassembler reasm;  // every topic
  std::uint64_t headings = 0;
  for (const net::CaptureDatagram& d : cap.datagrams) {
    net::CompletedMessage m;
    const TimeNs t = from_seconds(d.t_recv_s);
    const net::PushResult r = reasm.push(d.bytes, t, m);
    if (r == net::PushResult::kPending) continue;
    if (r != net::PushResult::kComplete) {
      if (!quiet) std::printf("line %d: %s\n", d.line, net::to_string(r));
      continue;
    }
    if (quiet) {
      if (m.type == net::kRobotHeadingType) ++headings;
      continue;
    }
    std::printf("t=%.6f msg_id=%u counter=%u topic=%s type=%s flags=%u bytes=%zu", d.t_recv_s,
                m.msg_id, m.topic_msg_counter, m.topic.c_str(), m.type.c_str(), m.flags,
                m.payload.size());
    if (m.type == net::kRobotHeadingType) {
      net::RobotHeadingMsg h;
      const net::RobotHeadingResult hr = net::deserialize(m.payload, h);
      if (hr == net::RobotHeadingResult::kOk) {
        ++headings;
        std::printf(" stamp=%u.%09u heading=%.6f q=(%.6f,%.6f,%.6f,%.6f) fyaw=%.6f",
                    h.stamp_sec, h.stamp_nsec, static_cast<double>(h.heading),
                    h.orientation_pr[0], h.orientation_pr[1], h.orientation_pr[2],
                    h.orientation_pr[3], static_cast<double>(h.fyaw_pr));
      } else {
        std::printf(" bad RobotHeading: %s", net::to_string(hr));
      }
    } else if (m.type == net::kJointStateType) {
      print_joint_state(m.payload);
    }
    std::printf("\n");
  }
  const net::ReassemblerCounters& c = reasm.counters();
  std::printf(
      "file=%s lines_skipped=%d datagrams=%" PRIu64 " reassembled=%" PRIu64
      " robot_headings=%" PRIu64 " pending_left=%zu\n"
      "bad_header=%" PRIu64 " unknown_topic=%" PRIu64 " bad_type=%" PRIu64
      " dropped_duplicate=%" PRIu64 " dropped_rejected=%" PRIu64 " bad_fragment=%" PRIu64
      " too_large=%" PRIu64 " bad_payload=%" PRIu64 " dropped_repeated_counter=%" PRIu64
      " dropped_stale_counter=%" PRIu64 " dropped_incomplete_evicted=%" PRIu64
      " counter_resets=%" PRIu64 "\n",
      file, cap.skipped_lines, c.datagrams, c.reassembled, headings, reasm.pending(),
      c.bad_header, c.unknown_topic, c.bad_type, c.dropped_duplicate, c.dropped_rejected,
      c.bad_fragment, c.too_large, c.bad_payload, c.dropped_repeated_counter,
      c.dropped_stale_counter, c.dropped_incomplete_evicted, c.counter_resets);
  return 0;
}

}  // namespace twinsight::tools
