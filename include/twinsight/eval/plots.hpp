// PNG plots of one evaluated sequence (docs/evaluation.md, "Plots"):
//   error_vs_distance.png  heading error (deg), foot error (px), ground error
//                          (% of distance) against true distance: scatter of
//                          every matched robot and the median per 0.5 m bin;
//   identity_timeline.png  per robot and frame: the label its tracklet carried,
//                          coloured right / wrong / none / missed / not visible;
//   ms_per_frame.png       whole-chain time per frame (when measured).
// Pure rendering from a RunResult (plot component); thread-compatible.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "twinsight/core/status.hpp"
#include "twinsight/eval/runner.hpp"

namespace twinsight::eval {

/// Median of the finite `y` per `bin_m`-wide bin of `x` (bins with fewer than
/// `min_count` values are left out); returns bin centres and medians.
void binned_median(const std::vector<double>& x, const std::vector<double>& y, double bin_m,
                   int min_count, std::vector<double>& centres, std::vector<double>& medians);

/// Three stacked panels, 900 x 900 px.
cv::Mat render_error_vs_distance(const Table1& t, const std::string& title);
/// One row per robot, 900 px wide.
cv::Mat render_identity_timeline(const Table1& t, const std::string& title);
/// 900 x 500 px; "no data" when `frame_ms` is empty.
cv::Mat render_ms_per_frame(const std::vector<double>& frame_ms, const std::string& title);

/// Writes the plots of `r` into `dir` (created if missing); ms_per_frame.png
/// only when r.frame_ms holds times. `written` gets the paths. kIoError naming
/// the file when one cannot be written.
Status write_eval_plots(const RunResult& r, const std::string& sequence_name,
                        const std::string& dir, std::vector<std::string>& written);

}  // namespace twinsight::eval
