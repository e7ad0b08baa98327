#include "twinsight/metrics/mot_tracking.hpp"

namespace twinsight::metrics {

MotTrackingConfig parse_mot_tracking_config(const config::Map& root) {
  MotTrackingConfig c{track::parse_tracker_config(root.map("tracker")),
                      track::parse_sequence_options(root.map("mot"))};
  root.finish();
  return c;
}

std::vector<track::BoxDetection> to_box_detections(const std::vector<MotRow>& detections) {
  std::vector<track::BoxDetection> dets;
  dets.reserve(detections.size());
  for (const MotRow& r : detections) {
    dets.push_back({r.frame,
                    cv::Rect2f(static_cast<float>(r.left_px), static_cast<float>(r.top_px),
                               static_cast<float>(r.width_px), static_cast<float>(r.height_px)),
                    static_cast<float>(r.conf)});
  }
  return dets;
}

std::vector<MotRow> to_mot_rows(const std::vector<track::TrackedBox>& boxes) {
  std::vector<MotRow> rows;
  rows.reserve(boxes.size());
  for (const track::TrackedBox& b : boxes) {
    MotRow r;
    r.frame = b.frame;
    r.id = b.id;
    r.left_px = b.box.x;
    r.top_px = b.box.y;
    r.width_px = b.box.width;
    r.height_px = b.box.height;
    r.conf = b.score;
    rows.push_back(r);
  }
  return rows;
}

std::vector<MotRow> track_mot(const std::vector<MotRow>& detections,
                              const track::TrackerConfig& tracker,
                              const track::SequenceOptions& sequence) {
  return to_mot_rows(track::track_sequence(to_box_detections(detections), tracker, sequence));
}

}  // namespace twinsight::metrics
