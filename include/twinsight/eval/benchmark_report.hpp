// The benchmark suite's report: pooled figures of the randomized scenarios,
// the worst scenario per metric, every scenario's row, breakdowns by camera
// height, light level, robot count and distance; as markdown, JSON and a PNG.
// Pure, thread-compatible.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "twinsight/eval/benchmark.hpp"

namespace twinsight::eval {

/// Rates of one group of robot-frames (a pooled set, a bin of a breakdown).
struct GroupFigures {
  std::string label;
  int scenarios = 0;
  Table1 pooled;  ///< Counts summed over the group (robot_frames kept for distance bins).
};

/// One figure's worst scenario.
struct WorstCase {
  std::string metric;    ///< detection, foot, heading, identification
  std::string scenario;  ///< Its name ("" when no scenario has the figure).
  double value = 0.0;    ///< Rate 0..1.
};

/// Detection, foot and heading rates of the counted robot-frames in one distance band.
struct DistanceBand {
  double min_m = 0.0, max_m = 0.0;
  int counted = 0, detected = 0;
  int foot_total = 0, foot_ok = 0;
  int heading_total = 0, heading_ok = 0;
};

struct BenchmarkReport {
  GroupFigures random_pooled;    ///< The randomized (evaluation-seed) scenarios, pooled.
  std::vector<WorstCase> worst;  ///< Over the randomized scenarios.
  std::vector<GroupFigures> by_camera_height, by_light_level, by_robot_count;
  std::vector<DistanceBand> by_distance;  ///< Randomized scenarios' counted robots.
  std::vector<ScenarioResult> scenarios;  ///< Every scenario, suite order.
};

/// Pools, finds the worst cases and bins the breakdowns.
BenchmarkReport make_report(const std::vector<ScenarioResult>& results);

/// Markdown: the headline table (pooled and worst), every scenario, the breakdowns.
std::string format_report_markdown(const BenchmarkReport& r);
/// The same figures as JSON (nlohmann::json, pretty-printed).
std::string format_report_json(const BenchmarkReport& r);
/// A summary picture: every scenario's rates, and the rates by distance.
cv::Mat render_report_png(const BenchmarkReport& r);

}  // namespace twinsight::eval
