// `twinsight label-export`: runs the detector, tracker and identifier over a
// recording (docs/recording.md) and writes the candidate boxes in the
// trainer's CSV label format (detect/labels.hpp, docs/detector.md), one row
// per detection, with the columns a person corrects by hand:
//   image_path,x,y,w,h,label,rel_heading_rad,heading_source,robot_id,score
// rel_heading_rad (the heading trainer's label, relative to the camera ray):
//   heading_source = broadcast: the detection's tracklet is identified and the
//     robot's broadcast heading is fresh: rho = wrap(psi_broadcast - psi_obs -
//     bearing), i.e. the robot's own IMU heading seen from the camera (the
//     better label: independent of the heading SVM being trained);
//   svm: otherwise the heading SVM's estimate; none: no estimate (empty cell).
// A frame without detections gets one row with w = h = 0 (a robot-free image).
// With `correct_with_truth` (synthetic recordings with gt.csv only) the
// hand-correction step is simulated: boxes matched to a visible ground-truth
// robot (greedy, IoU >= 0.5) take its box and relative heading
// (heading_source = truth), unmatched detections are removed, and missed
// robots are added. Offline, single-threaded; throws std::runtime_error naming
// the file on bad input. Thread-compatible.
#pragma once
#include <string>

#include "twinsight/net/heading_store.hpp"
#include "twinsight/net/reassembler.hpp"
#include "twinsight/pipeline/frame_processor.hpp"

namespace twinsight::replay {

struct LabelExportOptions {
  int every_nth_frame = 1;            ///< Export every n-th frame of the recording.
  bool correct_with_truth = false;    ///< Simulated hand correction from gt.csv.
  double min_visible_fraction = 0.3;  ///< Truth robots added / kept by the correction.
  double min_box_h_px = 16.0;         ///< Truth robots smaller than this are not added.
  net::ReassemblerConfig reassembly;
};

struct LabelExportResult {
  int frames = 0;         ///< Frames exported.
  int boxes = 0;          ///< Box rows written.
  int from_broadcast = 0, from_svm = 0, from_truth = 0, without_heading = 0;
  int added_from_truth = 0, removed_by_truth = 0;  ///< correct_with_truth only.
  std::string csv;        ///< The file's text.
};

/// `csv_path` is where the CSV will be written: image paths are made relative to its folder.
LabelExportResult export_labels(const std::string& rec_dir, const std::string& csv_path,
                                pipeline::ProcessorConfig cfg,
                                const net::HeadingStoreConfig& heading_cfg,
                                const LabelExportOptions& options);

}  // namespace twinsight::replay
