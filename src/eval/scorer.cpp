#include "twinsight/eval/scorer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "twinsight/core/angle.hpp"
#include "twinsight/core/decimal.hpp"
#include "twinsight/eval/runner.hpp"

namespace twinsight::eval {
namespace {

metrics::MotRow mot_row(int frame, int id, const cv::Rect2f& box) {
  metrics::MotRow r;
  r.frame = frame + 1;
  r.id = id;
  r.left_px = box.x;
  r.top_px = box.y;
  r.width_px = box.width;
  r.height_px = box.height;
  r.conf = 1.0;
  return r;
}

/// The tracklet detected this frame with exactly detection `d`'s box, or null.
const track::Tracklet* tracklet_of(const pipeline::FrameOutput& out, const Observation& d) {
  for (const auto& tr : out.tracklets) {
    if (!tr.history.empty() && tr.history.front().detected && tr.history.front().obs.box == d.box) {
      return &tr;
    }
  }
  return nullptr;
}

/// The label the identifier gave the tracklet, -1 when none (or no tracklet).
int label_of(const track::Tracklet* tr, const std::map<int, int>& robot_of_tracklet) {
  if (tr == nullptr) return -1;
  const auto it = robot_of_tracklet.find(tr->id);
  return it == robot_of_tracklet.end() ? -1 : it->second;
}

void add_match_counts(const FrameMatch& fm, Table1& t) {
  t.false_positives += fm.false_positives;
  t.false_positives_strict += fm.false_positives_strict;
  t.ignored_detections += fm.ignored;
  t.fallen_frames += fm.fallen;
  t.fallen_detected += fm.fallen_detected;
}

/// Foot, heading and ground of one detected eligible robot against its truth.
void add_estimates(const dataset::RobotTruth& g, const Observation& d, const ScoreOptions& opt,
                   Table1& t) {
  if (d.foot_status != FootStatus::kNotComputed) {
    ++t.foot_total;
    if (std::hypot(d.foot_px.x - g.foot_px.x, d.foot_px.y - g.foot_px.y) <= opt.foot_tolerance_px) {
      ++t.foot_ok;
    }
  }
  if (d.has_heading) {
    const double err = angle_distance(d.rel_heading_rad, g.rel_heading_rad);
    ++t.heading_total;
    t.heading_abs_error_sum_rad += err;
    if (err < opt.heading_tolerance_rad) ++t.heading_ok;
  }
  const double dist = std::hypot(g.ground_xy_m.x, g.ground_xy_m.y);
  if (d.ground_status == GroundStatus::kValid && dist >= opt.ground_min_distance_m &&
      dist <= opt.ground_max_distance_m) {
    ++t.ground_total;
    const double e = std::hypot(d.ground_xy_m.x - g.ground_xy_m.x, d.ground_xy_m.y - g.ground_xy_m.y);
    t.ground_rel_errors.push_back(e / dist);
  }
}

/// The per-robot record of the plots: what the chain made of truth `g` (detection `j`,
/// -1 when none). Reads the frame's matching; changes no metric.
RobotFrame robot_frame(int frame, const dataset::RobotTruth& g, TruthClass tc, int j,
                       const pipeline::FrameOutput& out,
                       const std::map<int, int>& robot_of_tracklet) {
  RobotFrame rf;
  rf.frame = frame;
  rf.robot_id = g.robot_id;
  rf.distance_m = std::hypot(g.ground_xy_m.x, g.ground_xy_m.y);
  rf.fallen = g.fallen;
  rf.visible_fraction = g.visible_fraction;
  rf.true_foot_px = g.foot_px;
  rf.true_rel_heading_rad = g.rel_heading_rad;
  rf.counted = tc == TruthClass::kEligible;
  const bool seen = tc != TruthClass::kInvisible && tc != TruthClass::kFallenHidden;
  if (!seen || j < 0) {
    // "Missed" is the bar's miss: an eligible (or visible fallen) robot.
    const bool counted = tc == TruthClass::kEligible || tc == TruthClass::kFallen;
    rf.state = !seen     ? RobotFrameState::kNotVisible
               : counted ? RobotFrameState::kMissed
                         : RobotFrameState::kNotCounted;
    return rf;
  }
  const Observation& d = out.observations[static_cast<std::size_t>(j)];
  rf.box = d.box;
  rf.foot_status = d.foot_status;
  if (d.foot_status != FootStatus::kNotComputed) {
    rf.foot_px = d.foot_px;
    rf.foot_error_px = std::hypot(d.foot_px.x - g.foot_px.x, d.foot_px.y - g.foot_px.y);
  }
  if (d.has_heading) {
    rf.rel_heading_rad = d.rel_heading_rad;
    rf.heading_error_rad = angle_distance(d.rel_heading_rad, g.rel_heading_rad);
  }
  if (d.ground_status == GroundStatus::kValid) {
    rf.ground_error_m =
        std::hypot(d.ground_xy_m.x - g.ground_xy_m.x, d.ground_xy_m.y - g.ground_xy_m.y);
  }
  rf.label = label_of(tracklet_of(out, d), robot_of_tracklet);
  if (rf.label < 0) {
    rf.state = RobotFrameState::kUnlabelled;
  } else {
    rf.state = rf.label == g.robot_id ? RobotFrameState::kRight : RobotFrameState::kWrong;
  }
  return rf;
}

}  // namespace

double Table1::ground_median_rel_error() const { return median(ground_rel_errors); }

int Table1::total_id_switches() const {
  int n = 0;
  for (const auto& [id, s] : id_switches) n += s;
  return n;
}

bool Scorer::is_opponent(int robot_id) const {
  const auto& o = opt_.opponent_ids;
  return std::find(o.begin(), o.end(), robot_id) != o.end();
}

void Scorer::add_frame(int frame, const std::vector<dataset::RobotTruth>& truth,
                       const pipeline::FrameOutput& out,
                       const std::map<int, int>& robot_of_tracklet) {
  ++t_.frames;
  const auto& dets = out.observations;
  std::vector<cv::Rect2f> boxes;
  boxes.reserve(dets.size());
  for (const Observation& d : dets) boxes.push_back(d.box);
  const FrameMatch fm = match_detections(truth, boxes, opt_.match);
  add_match_counts(fm, t_);
  IdVerdict id;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const dataset::RobotTruth& g = truth[i];
    const int j = fm.det_of_truth[i];
    const bool eligible = fm.truth_class[i] == TruthClass::kEligible;
    if (eligible) {
      ++t_.eligible;
      gt_rows_.push_back(mot_row(frame, g.robot_id, g.box));
    }
    if (j < 0 || !eligible) continue;
    ++t_.detected;
    const Observation& d = dets[static_cast<std::size_t>(j)];
    add_estimates(g, d, opt_, t_);
    const track::Tracklet* tr = tracklet_of(out, d);
    if (tr == nullptr) continue;
    if (tr->state == track::TrackletState::kConfirmed) {
      res_rows_.push_back(mot_row(frame, tr->id, d.box));
    }
    add_label(g.robot_id, label_of(tr, robot_of_tracklet), id);
  }
  if (id.counted) {
    ++t_.id_frames;
    if (id.right) ++t_.id_frames_right;
  }
  for (std::size_t i = 0; i < truth.size(); ++i) {
    t_.robot_frames.push_back(robot_frame(frame, truth[i], fm.truth_class[i], fm.det_of_truth[i],
                                          out, robot_of_tracklet));
  }
}

void Scorer::add_label(int robot_id, int label, IdVerdict& id) {
  if (is_opponent(robot_id)) {
    ++t_.opponent_frames;
    if (label < 0) return;
    ++t_.opponent_labelled_frames;  // any label is a teammate's: wrong
    id.counted = true;
    id.right = false;
    return;
  }
  if (label < 0) return;
  id.counted = true;
  if (label != robot_id) id.right = false;
  ++t_.id_labelled_frames[robot_id];
  const auto last = last_label_.find(robot_id);
  if (last != last_label_.end() && last->second != label) ++t_.id_switches[robot_id];
  last_label_[robot_id] = label;
}

std::string format_markdown(const Table1& t, const metrics::SequenceReport& mot) {
  char buf[4096];
  std::snprintf(
      buf, sizeof(buf),
      "| test | twinsight | paper (Table 1) | n |\n"
      "|---|---|---|---|\n"
      "| robot detection (IoU >= 0.5, >= 50 %% visible, 1-6 m) | %.1f %% | 88 %% | %d |\n"
      "| false positives per 1000 frames | %.1f | 7 | %d frames |\n"
      "| false positives per 1000 frames, strict | %.1f | - | %d ignored |\n"
      "| fallen robots detected | %.1f %% | - | %d |\n"
      "| foot detection (within 8 px) | %.1f %% | 89 %% | %d |\n"
      "| heading estimation (error < 18 deg) | %.1f %% | 74 %% | %d |\n"
      "| heading mean abs error | %.1f deg | 17 deg | %d |\n"
      "| ground position median error (1-5 m) | %.2f %% of distance | - | %zu |\n"
      "| robot identification (frames with all labels right) | %.1f %% | 90 %% | %d |\n"
      "| identity switches | %d | - | |\n"
      "| MOTA / MOTP(1-IoU) / IDF1 / HOTA | %.1f / %.3f / %.1f / %.1f | - | |\n",
      100 * t.detection_rate(), t.eligible, t.fp_per_1000_frames(), t.frames,
      t.fp_strict_per_1000_frames(), t.ignored_detections,
      100 * t.fallen_rate(), t.fallen_frames, 100 * t.foot_rate(), t.foot_total,
      100 * t.heading_rate(), t.heading_total, rad_to_deg(t.heading_mae_rad()), t.heading_total,
      100 * t.ground_median_rel_error(), t.ground_rel_errors.size(), 100 * t.id_rate(),
      t.id_frames, t.total_id_switches(), 100 * mot.mot.mota, mot.mot.motp, 100 * mot.mot.idf1,
      100 * mot.hota.hota);
  std::string md = buf;
  if (t.opponent_frames > 0) {
    std::snprintf(buf, sizeof(buf),
                  "| opponents carrying a teammate's label | %.1f %% of their frames | - | %d |\n",
                  100 * t.opponent_mislabel_rate(), t.opponent_frames);
    md += buf;
  }
  return md;
}

std::string format_json(const Table1& t, const metrics::SequenceReport& mot) {
  const auto fig = [](double v) { return round_significant(v, 6); };
  nlohmann::ordered_json j;
  j["frames"] = t.frames;
  j["detection_rate"] = fig(t.detection_rate());
  j["eligible"] = t.eligible;
  j["false_positives"] = t.false_positives;
  j["fp_per_1000_frames"] = fig(t.fp_per_1000_frames());
  j["false_positives_strict"] = t.false_positives_strict;
  j["fp_strict_per_1000_frames"] = fig(t.fp_strict_per_1000_frames());
  j["ignored_detections"] = t.ignored_detections;
  j["fallen_rate"] = fig(t.fallen_rate());
  j["foot_rate"] = fig(t.foot_rate());
  j["heading_rate"] = fig(t.heading_rate());
  j["heading_mae_deg"] = fig(rad_to_deg(t.heading_mae_rad()));
  j["ground_median_rel_error"] = fig(t.ground_median_rel_error());
  j["id_rate"] = fig(t.id_rate());
  j["id_frames"] = t.id_frames;
  j["id_switches"] = t.total_id_switches();
  j["mota"] = fig(mot.mot.mota);
  j["motp"] = fig(mot.mot.motp);
  j["idf1"] = fig(mot.mot.idf1);
  j["hota"] = fig(mot.hota.hota);
  if (t.opponent_frames > 0) {
    j["opponent_frames"] = t.opponent_frames;
    j["opponent_mislabel_rate"] = fig(t.opponent_mislabel_rate());
  }
  return j.dump();
}

}  // namespace twinsight::eval
