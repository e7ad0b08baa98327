#include "twinsight/eval/runner.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>

namespace twinsight::eval {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size()));
  return v[std::min(v.size() - 1, i)];
}

std::vector<int> team_of(const dataset::Sequence& seq) {
  std::set<int> ids;
  for (const auto& f : seq.truth) {
    for (const auto& r : f) {
      if (!seq.is_opponent(r.robot_id)) ids.insert(r.robot_id);
    }
  }
  return {ids.begin(), ids.end()};
}

std::string team_mismatch(const std::vector<int>& team, const std::vector<int>& configured) {
  if (configured.empty()) return "";
  auto list = [](const std::vector<int>& ids) {
    std::string out;
    for (const int id : ids) out += (out.empty() ? "" : ", ") + std::to_string(id);
    return "[" + out + "]";
  };
  std::vector<int> unidentifiable, absent;
  for (const int id : team) {
    if (std::find(configured.begin(), configured.end(), id) == configured.end()) {
      unidentifiable.push_back(id);
    }
  }
  for (const int id : configured) {
    if (std::find(team.begin(), team.end(), id) == team.end()) absent.push_back(id);
  }
  if (unidentifiable.empty() && absent.empty()) return "";
  std::string msg = "the sequence's team is " + list(team) + ", identifier.robot_ids is " +
                    list(configured);
  if (!unidentifiable.empty()) msg += ": robots " + list(unidentifiable) + " cannot be identified";
  if (!absent.empty()) msg += (unidentifiable.empty() ? ": " : "; ") + std::string("robots ") +
                              list(absent) + " are not in the sequence";
  return msg;
}

geometry::CameraPose camera_pose_of(const dataset::FrameInfo& f) {
  return {f.cam_height_m, f.cam_pitch_rad, f.cam_roll_rad, 0.0};
}

HeadingFeed::HeadingFeed(const dataset::Sequence& seq) {
  for (const auto& h : seq.headings) {
    if (!h.lost) arrivals_.push_back(h);
  }
  std::stable_sort(arrivals_.begin(), arrivals_.end(), [](const auto& a, const auto& b) {
    return a.recv_stamp_ns < b.recv_stamp_ns;
  });
}

void HeadingFeed::feed_until(TimeNs t, net::HeadingStore& store) {
  while (next_ < arrivals_.size() && arrivals_[next_].recv_stamp_ns <= t) {
    const auto& h = arrivals_[next_++];
    store.add(h.robot_id, h.recv_stamp_ns, h.sender_stamp_ns, h.heading_rad);
  }
}

double RunResult::median_frame_ms() const { return median(frame_ms); }

RunResult run_sequence(const dataset::Sequence& seq, pipeline::ProcessorConfig cfg,
                       const net::HeadingStoreConfig& heading_cfg, const ScoreOptions& score,
                       const RunOptions& run) {
  if (seq.frames.empty()) throw std::runtime_error(seq.dir + ": sequence has no frames");
  auto image_of = [&](int i) { return run.frame_image ? run.frame_image(i) : seq.load_frame(i); };
  const cv::Mat first = image_of(0);
  if (first.empty()) throw std::runtime_error(seq.frame_path(0) + ": cannot read frame");
  if (run.use_sequence_camera) cfg.camera.calibration_file = seq.camera_path();
  if (cfg.identifier.robot_ids.empty()) cfg.identifier.robot_ids = team_of(seq);
  pipeline::FrameProcessor proc(cfg, first.size());
  net::HeadingStore store(heading_cfg);
  const pipeline::StoreLookup lookup(store, cfg.identifier.robot_ids);

  HeadingFeed feed(seq);

  RunResult result;
  ScoreOptions scoring = score;
  scoring.opponent_ids = seq.opponent_ids;
  Scorer scorer(scoring);
  pipeline::FrameOutput out;
  const int n = run.max_frames < 0 ? static_cast<int>(seq.frames.size())
                                   : std::min<int>(run.max_frames, static_cast<int>(seq.frames.size()));
  for (int i = 0; i < n; ++i) {
    const dataset::FrameInfo& f = seq.frames[static_cast<std::size_t>(i)];
    const cv::Mat img = i == 0 ? first : image_of(i);
    if (img.empty()) throw std::runtime_error(seq.frame_path(i) + ": cannot read frame");
    if (run.before_frame) run.before_frame(f.stamp_ns);
    feed.feed_until(f.stamp_ns, store);
    if (run.use_sequence_camera) proc.set_camera_pose(camera_pose_of(f), f.observer_heading_rad);
    const TimeNs t0 = monotonic_now();
    proc.process(img, f.stamp_ns, lookup, out);
    result.frame_ms.push_back(to_seconds(monotonic_now() - t0) * 1e3);
    std::map<int, int> labels;
    for (const auto& tr : out.tracklets) labels[tr.id] = proc.identifier().robot_for_tracklet(tr.id);
    scorer.add_frame(i, seq.truth[static_cast<std::size_t>(i)], out, labels);
    if (run.on_frame) run.on_frame(i, out, proc);
  }
  result.table = scorer.table();
  result.mot = metrics::evaluate_sequence(seq.dir, scorer.mot_gt(), scorer.mot_result());
  return result;
}

}  // namespace twinsight::eval
