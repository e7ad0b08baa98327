#include "twinsight/eval/foot_replay.hpp"

#include <cmath>
#include <map>
#include <ostream>
#include <stdexcept>

#include "twinsight/dataset/csv.hpp"
#include "twinsight/eval/robot_frames_csv.hpp"

namespace twinsight::eval {

std::vector<FootBox> read_foot_boxes(const std::string& path) {
  const dataset::CsvTable t = dataset::CsvTable::load(path);
  const bool has_counted = t.has_column("counted");
  std::vector<FootBox> out;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.text(i, "box_x_px").empty()) continue;  // Not detected (or not visible).
    FootBox b;
    b.frame = static_cast<int>(t.integer(i, "frame"));
    b.robot_id = static_cast<int>(t.integer(i, "robot_id"));
    b.visible_fraction = t.number(i, "visible_fraction");
    b.true_foot_px = cv::Point2f(static_cast<float>(t.number(i, "true_foot_u_px")),
                                 static_cast<float>(t.number(i, "true_foot_v_px")));
    b.box = cv::Rect2f(
        static_cast<float>(t.number(i, "box_x_px")), static_cast<float>(t.number(i, "box_y_px")),
        static_cast<float>(t.number(i, "box_w_px")), static_cast<float>(t.number(i, "box_h_px")));
    b.counted = !has_counted || t.integer(i, "counted") != 0;
    out.push_back(b);
  }
  return out;
}

FootReplay replay_foot(const dataset::Sequence& seq, const std::vector<FootBox>& boxes,
                       const foot::FootConfig& config, double tolerance_px) {
  std::map<int, std::vector<const FootBox*>> by_frame;
  for (const FootBox& b : boxes) by_frame[b.frame].push_back(&b);
  foot::FootDetector det(config);
  FootReplay r;
  for (const dataset::FrameInfo& f : seq.frames) {
    const auto it = by_frame.find(f.frame);
    const cv::Mat img = seq.load_frame(f.frame);
    if (img.empty()) {
      if (it == by_frame.end()) continue;  // Nothing to refine: as a dropped frame.
      throw std::runtime_error(seq.frame_path(f.frame) + ": cannot read the frame image");
    }
    det.observe_frame(img);
    if (it == by_frame.end()) continue;
    std::vector<cv::Rect2f> others;
    for (const FootBox* b : it->second) others.push_back(b->box);
    for (const FootBox* b : it->second) {
      Observation obs;
      obs.box = b->box;
      FootReplayRow row;
      row.in = *b;
      row.status = det.refine(img, obs, others);
      row.foot_px = obs.foot_px;
      row.error_px =
          std::hypot(obs.foot_px.x - b->true_foot_px.x, obs.foot_px.y - b->true_foot_px.y);
      if (b->counted) {
        ++r.counted;
        if (row.error_px <= tolerance_px) ++r.ok;
      }
      r.rows.push_back(row);
    }
  }
  return r;
}

void write_foot_replay_csv(const FootReplay& r, std::ostream& os) {
  os << "frame,robot_id,visible_fraction,true_foot_u_px,true_foot_v_px,box_x_px,box_y_px,"
        "box_w_px,box_h_px,foot_u_px,foot_v_px,foot_status,foot_error_px,counted\n";
  for (const FootReplayRow& x : r.rows) {
    os << x.in.frame << ',' << x.in.robot_id << ',' << x.in.visible_fraction << ','
       << x.in.true_foot_px.x << ',' << x.in.true_foot_px.y << ',' << x.in.box.x << ','
       << x.in.box.y << ',' << x.in.box.width << ',' << x.in.box.height << ',' << x.foot_px.x << ','
       << x.foot_px.y << ',' << to_string(x.status)
       << ',' << x.error_px << ',' << (x.in.counted ? 1 : 0) << '\n';
  }
}

}  // namespace twinsight::eval
