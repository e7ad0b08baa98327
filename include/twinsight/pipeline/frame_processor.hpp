// The per-frame perception and identification chain, shared by the daemon's
// pipeline thread and the offline tools (eval, replay, bench), so that both
// run exactly the same code:
//   detect -> heading -> foot -> ground (+ absolute heading) -> track -> identify
// Owned by one thread (thread-compatible). Construction loads the models and
// the calibration and throws std::runtime_error naming the file on failure
// (start-up); the per-frame calls never throw.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/observation.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/detect/detector.hpp"
#include "twinsight/detect/size_gate.hpp"
#include "twinsight/foot/foot.hpp"
#include "twinsight/geometry/camera.hpp"
#include "twinsight/heading/estimator.hpp"
#include "twinsight/heading/filter.hpp"
#include "twinsight/ident/heading_lookup.hpp"
#include "twinsight/ident/identifier.hpp"
#include "twinsight/net/heading_store.hpp"
#include "twinsight/team/marker.hpp"
#include "twinsight/team/team_bank.hpp"
#include "twinsight/track/tracker.hpp"

namespace twinsight::pipeline {

/// Config key `heading:`.
struct HeadingStageConfig {
  bool enabled = true;
  std::string model_path = "data/models/heading";  ///< Prefix of .svm + .yaml.
  /// `heading.filter`: per-tracklet temporal filter (heading/filter.hpp).
  heading::HeadingFilterConfig filter;
};
HeadingStageConfig parse_heading_stage_config(const config::Map& m);
/// The `heading:` section's keys.
const config::Section<HeadingStageConfig>& heading_stage_config_schema();

/// All tunables of the chain (one struct per component, as in the YAML file).
struct ProcessorConfig {
  detect::DetectorConfig detector;
  detect::SizeGateConfig size_gate;
  HeadingStageConfig heading;
  foot::FootConfig foot;
  team::TeamConfig team;
  geometry::CameraConfig camera;
  track::TrackerConfig tracker;
  ident::IdentifierConfig identifier;
};

enum class Step : std::uint8_t {
  kDetect, kHeading, kFoot, kTeam, kGround, kTrack, kIdentify, kCount
};
const char* to_string(Step s);

/// What the chain made of one frame. Plain data.
struct FrameOutput {
  TimeNs stamp_ns = 0;
  std::vector<Observation> observations;
  std::vector<track::Tracklet> tracklets;
  std::vector<ident::RobotEstimate> robots;
  int size_rejected = 0;  ///< Detections the size gate dropped this frame (detect::BoxSize).
  std::array<TimeNs, static_cast<std::size_t>(Step::kCount)> step_ns{};  ///< Time per step.
};

/// ident::HeadingLookup over a net::HeadingStore (headings are absolute yaw).
class StoreLookup final : public ident::HeadingLookup {
 public:
  StoreLookup(const net::HeadingStore& store, std::vector<int> robot_ids)
      : store_(store), ids_(std::move(robot_ids)) {}
  [[nodiscard]] std::vector<int> robots() const override;
  [[nodiscard]] std::optional<double> heading_at(int robot_id, TimeNs t) const override;
  [[nodiscard]] bool is_stale(int robot_id, TimeNs now) const override;

 private:
  const net::HeadingStore& store_;
  std::vector<int> ids_;
};

class FrameProcessor {
 public:
  /// Loads the detector and heading models and the calibration. Throws
  /// std::runtime_error naming the file on failure. `image_size` is the
  /// frame size (C_max, the tracker's image diagonal).
  FrameProcessor(const ProcessorConfig& cfg, cv::Size image_size);

  /// Runs the whole chain on one frame. `headings` feeds identification.
  void process(const cv::Mat& bgr, TimeNs stamp, const ident::HeadingLookup& headings,
               FrameOutput& out);

  /// detector.min_window_h_px against the smallest window the detector scans (raised():
  /// the scan starts higher; callers report it at start-up).
  [[nodiscard]] detect::WindowHeightClamp min_window_h_clamp() const {
    return detector_->min_window_h_clamp();
  }

  // The steps, in order, for callers that time or skip them separately.
  /// The detector, then the size gate (detect::judge_box_size with the current camera
  /// pose): boxes too short or too tall for where they stand are dropped and counted.
  void detect(const cv::Mat& bgr, FrameOutput& out);
  void estimate_headings(const cv::Mat& bgr, FrameOutput& out);
  void refine_feet(const cv::Mat& bgr, FrameOutput& out);
  /// team.enabled: each observation's shoulder band read for the other team's colour
  /// (team::read_marker, with the field hue the foot stage estimated).
  void read_team_markers(const cv::Mat& bgr, FrameOutput& out);
  void locate(FrameOutput& out);
  /// Tracker update, then (heading.filter.enabled) the per-tracklet heading
  /// filter: each associated observation's rel/abs heading and confidence are
  /// replaced by the filtered ones, in out.observations and in the tracklets'
  /// history (the raw per-frame estimates stay in raw_headings()). The tracker
  /// keeps the filtered heading of each newest sample (Tracker::amend_newest_heading).
  /// Then each tracklet's team verdict (Tracklet::team) from its marker views.
  void track(TimeNs stamp, FrameOutput& out);
  void identify(const ident::HeadingLookup& headings, TimeNs stamp, FrameOutput& out);

  /// New tunables from the next frame (models are not reloaded: restart keys).
  void set_tunables(const ProcessorConfig& cfg);
  /// Camera pose from the robot's kinematics (or config), from the next frame.
  void set_camera_pose(const geometry::CameraPose& pose, double observer_heading_rad);

  [[nodiscard]] const track::Tracker& tracker() const { return tracker_; }
  [[nodiscard]] const ident::Identifier& identifier() const { return identifier_; }
  [[nodiscard]] const geometry::CameraModel& camera() const { return camera_; }
  /// Detections dropped by the size gate since construction.
  [[nodiscard]] std::uint64_t size_rejected_total() const { return size_rejected_total_; }
  [[nodiscard]] bool has_heading_model() const { return heading_ != nullptr; }
  /// The heading stage's per-frame predictions of the last frame, parallel to
  /// FrameOutput::observations (unfiltered; empty without a heading model).
  [[nodiscard]] const std::vector<heading::HeadingPrediction>& raw_headings() const {
    return raw_headings_;
  }

 private:
  ProcessorConfig cfg_;
  std::unique_ptr<detect::Detector> detector_;
  std::unique_ptr<heading::HeadingEstimator> heading_;
  std::vector<heading::HeadingPrediction> raw_headings_;
  heading::HeadingFilterBank heading_filters_;
  foot::FootDetector foot_;
  team::TeamBank teams_;
  geometry::CameraModel camera_;
  double observer_heading_rad_;
  track::Tracker tracker_;
  ident::Identifier identifier_;
  std::uint64_t size_rejected_total_ = 0;

  void filter_headings(TimeNs stamp, FrameOutput& out);
  void judge_teams(TimeNs stamp, FrameOutput& out);
};

/// Reads the processor's sections (`detector`, `size_gate`, `heading`, `foot`, `team`, `camera`,
/// `tracker`, `identifier`) from `root`; other keys are left for the caller.
ProcessorConfig parse_processor_config(const config::Map& root);

}  // namespace twinsight::pipeline
