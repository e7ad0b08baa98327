#include "twinsight/replay/label_export.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "twinsight/core/angle.hpp"
#include "twinsight/dataset/sequence.hpp"
#include "twinsight/eval/runner.hpp"
#include "twinsight/record/datagram_log.hpp"

namespace twinsight::replay {
namespace fs = std::filesystem;
namespace {

double iou(const cv::Rect2f& a, const cv::Rect2f& b) {
  const double inter = (a & b).area();
  const double uni = static_cast<double>(a.area()) + b.area() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

struct Row {
  cv::Rect2f box;
  bool has_heading = false;
  double rel_heading_rad = 0.0;
  const char* source = "none";
  int robot_id = -1;
  double score = 0.0;
  bool fallen = false;
};

// A CSV row for detection o: its box and score, and the identified robot's broadcast heading
// (relative to the observer) or else the SVM's.
Row row_of(const Observation& o, const pipeline::FrameOutput& out,
           const pipeline::FrameProcessor& proc, const dataset::FrameInfo& fi) {
  Row row;
  row.box = o.box;
  row.score = o.score;
  // The detection's tracklet: the one whose newest sample is this detection.
  for (const track::Tracklet& t : out.tracklets) {
    if (t.history.empty() || !t.history.front().detected ||
        t.history.front().stamp_ns != out.stamp_ns || t.history.front().obs.box != o.box) {
      continue;
    }
    row.robot_id = proc.identifier().robot_for_tracklet(t.id);
    for (const ident::RobotEstimate& e : out.robots) {
      if (e.robot_id == row.robot_id && e.tracklet_id == t.id &&
          e.state == ident::IdState::kIdentified && o.ground_status == GroundStatus::kValid) {
        row.has_heading = true;
        row.rel_heading_rad = wrap_angle(e.heading_rad - fi.observer_heading_rad - o.bearing_rad);
        row.source = "broadcast";
      }
    }
    break;
  }
  if (!row.has_heading && o.has_heading) {
    row.has_heading = true;
    row.rel_heading_rad = o.rel_heading_rad;
    row.source = "svm";
  }
  return row;
}

// A person keeps a good box's broadcast heading, and types the heading of the others.
void take_truth(Row& row, const dataset::RobotTruth& t) {
  row.box = t.box;
  row.robot_id = t.robot_id;
  row.fallen = t.fallen;
  if (t.fallen) {
    row.has_heading = false;
    row.source = "none";
  } else if (std::string(row.source) != "broadcast") {
    row.has_heading = true;
    row.rel_heading_rad = t.rel_heading_rad;
    row.source = "truth";
  }
}

// The rows as a person corrects them against the frame's truth: a row matching a truth box
// (IoU >= 0.5, greedy) takes it, the others go, truth boxes no row took are added.
std::vector<Row> corrected_with_truth(const std::vector<Row>& rows,
                                      const std::vector<dataset::RobotTruth>& frame_truth,
                                      const LabelExportOptions& options, LabelExportResult& r) {
  std::vector<const dataset::RobotTruth*> truth;
  for (const auto& t : frame_truth) {
    if (t.visible_fraction >= options.min_visible_fraction &&
        t.box.height >= options.min_box_h_px) {
      truth.push_back(&t);
    }
  }
  std::vector<bool> used(truth.size(), false);
  std::vector<Row> corrected;
  for (const Row& row : rows) {
    int best = -1;
    double best_iou = 0.5;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const double o = used[i] ? 0.0 : iou(row.box, truth[i]->box);
      if (o >= best_iou) {
        best_iou = o;
        best = static_cast<int>(i);
      }
    }
    if (best < 0) {
      ++r.removed_by_truth;
      continue;
    }
    used[static_cast<std::size_t>(best)] = true;
    corrected.push_back(row);
    take_truth(corrected.back(), *truth[static_cast<std::size_t>(best)]);
  }
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (used[i]) continue;
    Row row;
    take_truth(row, *truth[i]);
    corrected.push_back(row);
    ++r.added_from_truth;
  }
  return corrected;
}

// Appends the frame's CSV lines (one empty line when it has no rows) and counts them.
void append_rows(const std::string& image, const std::vector<Row>& rows, LabelExportResult& r) {
  char buf[512];
  if (rows.empty()) {
    r.csv += image + ",0,0,0,0,,,,,\n";
  }
  for (const Row& row : rows) {
    char heading[32] = "";
    if (row.has_heading) std::snprintf(heading, sizeof heading, "%.5f", row.rel_heading_rad);
    std::snprintf(buf, sizeof buf, "%s,%.2f,%.2f,%.2f,%.2f,%s,%s,%s,%d,%.3f\n", image.c_str(),
                  row.box.x, row.box.y, row.box.width, row.box.height,
                  row.fallen ? "fallen" : "robot", heading, row.source, row.robot_id, row.score);
    r.csv += buf;
    ++r.boxes;
    if (!row.has_heading) {
      ++r.without_heading;
    } else if (std::string(row.source) == "broadcast") {
      ++r.from_broadcast;
    } else if (std::string(row.source) == "svm") {
      ++r.from_svm;
    } else {
      ++r.from_truth;
    }
  }
}

}  // namespace

LabelExportResult export_labels(const std::string& rec_dir, const std::string& csv_path,
                                pipeline::ProcessorConfig cfg,
                                const net::HeadingStoreConfig& heading_cfg,
                                const LabelExportOptions& options) {
  dataset::Sequence seq = dataset::load_sequence(rec_dir);
  (void)record::load_datagram_headings(rec_dir, seq, options.reassembly);
  bool has_truth = false;
  for (const auto& f : seq.truth) has_truth = has_truth || !f.empty();
  if (options.correct_with_truth && !has_truth) {
    throw std::runtime_error(rec_dir + ": --correct-with-truth needs gt.csv");
  }
  if (cfg.identifier.robot_ids.empty() && !has_truth) {
    std::set<int> ids;
    for (const auto& h : seq.headings) ids.insert(h.robot_id);
    cfg.identifier.robot_ids.assign(ids.begin(), ids.end());
  }
  const fs::path csv_dir = fs::absolute(fs::path(csv_path)).parent_path();
  LabelExportResult r;
  r.csv = "image_path,x,y,w,h,label,rel_heading_rad,heading_source,robot_id,score\n";
  const int every = std::max(1, options.every_nth_frame);

  eval::RunOptions run;
  run.on_frame = [&](int frame, const pipeline::FrameOutput& out,
                     const pipeline::FrameProcessor& proc) {
    if (frame % every != 0) return;
    const dataset::FrameInfo& fi = seq.frames[static_cast<std::size_t>(frame)];
    std::vector<Row> rows;
    for (const Observation& o : out.observations) rows.push_back(row_of(o, out, proc, fi));
    if (options.correct_with_truth) {
      rows = corrected_with_truth(rows, seq.truth[static_cast<std::size_t>(frame)], options, r);
    }
    const std::string image =
        fs::relative(fs::absolute(fs::path(seq.frame_path(frame))), csv_dir).string();
    append_rows(image, rows, r);
    ++r.frames;
  };
  (void)eval::run_sequence(seq, cfg, heading_cfg, {}, run);
  return r;
}

}  // namespace twinsight::replay
