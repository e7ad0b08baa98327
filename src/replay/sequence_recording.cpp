#include "twinsight/replay/sequence_recording.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "twinsight/dataset/sequence.hpp"
#include "twinsight/sim/broadcast.hpp"

namespace twinsight::replay {
namespace {

/// gt.csv with frame numbers mapped through `new_index` (-1: row dropped).
void copy_labels(const std::string& from, const std::string& to, const std::vector<int>& new_index) {
  std::ifstream in(from);
  if (!in) return;  // a sequence without ground truth
  std::ofstream out(to);
  if (!out) throw std::runtime_error(to + ": cannot write");
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      out << line << '\n';
      header = false;
      continue;
    }
    if (line.empty()) continue;
    const std::size_t comma = line.find(',');
    const int frame = std::stoi(line.substr(0, comma));
    if (frame < 0 || frame >= static_cast<int>(new_index.size()) || new_index[frame] < 0) continue;
    out << new_index[frame] << line.substr(comma) << '\n';
  }
  if (!out) throw std::runtime_error(to + ": cannot write");
}

}  // namespace

SequenceRecordingResult record_sequence(const std::string& seq_dir, const std::string& rec_dir,
                                        const SequenceRecordingOptions& options) {
  const dataset::Sequence seq = dataset::load_sequence(seq_dir);
  std::set<int> team;
  for (const auto& f : seq.truth) {
    for (const auto& t : f) team.insert(t.robot_id);
  }
  for (const auto& h : seq.headings) team.insert(h.robot_id);
  record::RecordingInfo info;
  info.source = "sequence:" + seq_dir;
  info.calibration_file = seq.camera_path();
  info.robot_ids.assign(team.begin(), team.end());
  record::RecordingConfig rc = options.recording;
  rc.enabled = true;
  record::Recorder rec(rc, rec_dir, info, record::Overflow::kWait);
  rec.start();

  SequenceRecordingResult result;
  // Broadcasts in arrival order, as the receiver would have seen them.
  std::vector<dataset::HeadingRecord> arrivals;
  for (const auto& h : seq.headings) {
    if (!h.lost) arrivals.push_back(h);
  }
  std::stable_sort(arrivals.begin(), arrivals.end(), [](const auto& a, const auto& b) {
    return a.recv_stamp_ns < b.recv_stamp_ns;
  });
  struct Sender {
    int port = 0;
    std::uint16_t msg_id = 0, counter = 0;
  };
  std::map<int, Sender> senders;
  int i = 0;
  for (const int id : team) senders[id].port = options.first_source_port + i++;
  for (const auto& h : arrivals) {
    Sender& s = senders[h.robot_id];
    ++s.msg_id;
    ++s.counter;  // the reference starts its per-topic counter at 1
    sim::HeadingMessage m;
    m.robot_id = h.robot_id;
    m.send_stamp_ns = h.send_stamp_ns;
    m.recv_stamp_ns = h.recv_stamp_ns;
    m.sender_stamp_ns = h.sender_stamp_ns;
    m.heading_rad = h.heading_rad;
    for (const auto& d : sim::heading_datagrams(m, s.msg_id, s.counter)) {
      (void)rec.offer_datagram(d, h.recv_stamp_ns, "127.0.0.1", s.port, h.robot_id);
      ++result.datagrams;
    }
    ++result.messages;
  }
  // Frames with an image, renumbered from 0 (as the recorder numbers them).
  std::vector<int> new_index(seq.frames.size(), -1);
  const int every = std::max(1, rc.every_nth_frame);
  int offered = 0, kept = 0;
  for (const auto& f : seq.frames) {
    if (!std::filesystem::exists(seq.frame_path(f.frame))) continue;  // `sim --every N`
    const cv::Mat img = seq.load_frame(f.frame);
    if (img.empty()) throw std::runtime_error(seq.frame_path(f.frame) + ": cannot read frame");
    record::FramePose pose{f.observer_x_m,  f.observer_y_m,  f.observer_heading_rad,
                           f.cam_height_m, f.cam_pitch_rad, f.cam_roll_rad};
    if (offered++ % every == 0) new_index[static_cast<std::size_t>(f.frame)] = kept++;
    (void)rec.offer_frame(Frame{img, f.stamp_ns, static_cast<std::uint64_t>(f.frame)}, pose);
    ++result.frames;
  }
  rec.stop();
  result.state = rec.state();
  result.counters = rec.counters();
  if (options.copy_labels) {
    // Only frames the recorder wrote keep their labels.
    for (int& n : new_index) {
      if (n >= static_cast<int>(result.counters.frames_written)) n = -1;
    }
    copy_labels(seq_dir + "/gt.csv", rec_dir + "/gt.csv", new_index);
  }
  return result;
}

}  // namespace twinsight::replay
