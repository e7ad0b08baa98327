#include "twinsight/track/sequence.hpp"

#include <algorithm>
#include <map>
#include <string>

namespace twinsight::track {

SequenceOptions parse_sequence_options(const config::Map& m) {
  SequenceOptions o;
  m.read("fps", o.fps, 1e-3, 1e4);
  m.read("image_width_px", o.image_size.width, 1, 100000);
  m.read("image_height_px", o.image_size.height, 1, 100000);
  m.read("backfill_tentative", o.backfill_tentative);
  std::string report =
      o.report == ReportPolicy::kConfirmedAndLost ? "confirmed_and_lost" : "confirmed_detected";
  m.read_choice("report", report, {"confirmed_detected", "confirmed_and_lost"});
  o.report = report == "confirmed_and_lost" ? ReportPolicy::kConfirmedAndLost
                                            : ReportPolicy::kConfirmedDetected;
  std::string box = o.box == BoxSource::kDetection ? "detection" : "filtered";
  m.read_choice("box", box, {"filtered", "detection"});
  o.box = box == "detection" ? BoxSource::kDetection : BoxSource::kFiltered;
  m.finish();
  return o;
}

std::vector<TrackedBox> track_sequence(const std::vector<BoxDetection>& detections,
                                       const TrackerConfig& config,
                                       const SequenceOptions& options) {
  std::map<int, std::vector<Observation>> by_frame;
  int last_frame = 0;
  for (const BoxDetection& d : detections) {
    Observation o;
    o.box = d.box;
    o.score = d.score;
    by_frame[d.frame].push_back(o);
    last_frame = std::max(last_frame, d.frame);
  }
  Tracker tracker(config, options.image_size);
  std::vector<TrackedBox> out;
  std::map<int, std::vector<TrackedBox>> tentative;  // id -> boxes before confirmation
  const int first_frame = by_frame.empty() ? 1 : std::min(1, by_frame.begin()->first);
  static const std::vector<Observation> kNone;
  for (int f = first_frame; f <= last_frame; ++f) {
    const auto it = by_frame.find(f);
    const TimeNs stamp = from_seconds(static_cast<double>(f) / options.fps);
    const auto& tracks = tracker.update(it == by_frame.end() ? kNone : it->second, stamp);
    for (const Tracklet& t : tracks) {
      const bool detected = !t.history.empty() && t.history.front().detected;
      const bool use_det = detected && options.box == BoxSource::kDetection;
      TrackedBox b{f, t.id + 1, use_det ? t.history.front().obs.box : t.box,
                   detected ? t.history.front().obs.score : 0.0F};
      if (t.state == TrackletState::kTentative) {
        if (options.backfill_tentative && detected) tentative[t.id].push_back(b);
        continue;
      }
      if (const auto tt = tentative.find(t.id); tt != tentative.end()) {
        out.insert(out.end(), tt->second.begin(), tt->second.end());
        tentative.erase(tt);
      }
      if (t.state == TrackletState::kConfirmed ||
          (t.state == TrackletState::kLost && options.report == ReportPolicy::kConfirmedAndLost)) {
        if (t.state == TrackletState::kConfirmed && !detected) continue;
        out.push_back(b);
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const TrackedBox& a, const TrackedBox& b) {
    return a.frame != b.frame ? a.frame < b.frame : a.id < b.id;
  });
  return out;
}

}  // namespace twinsight::track
