#include "twinsight/pipeline/frame_processor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "twinsight/core/paths.hpp"

namespace twinsight::pipeline {
namespace {

geometry::CameraModel load_camera(const geometry::CameraConfig& cfg) {
  return geometry::CameraModel(
      geometry::CameraCalibration::load(resolve_data_path(cfg.calibration_file)), cfg.pose());
}

std::unique_ptr<detect::Detector> load_detector(const detect::DetectorConfig& cfg) {
  detect::DetectorConfig resolved = cfg;
  if (!resolved.model_path.empty()) resolved.model_path = resolve_data_path(resolved.model_path);
  auto made = detect::Detector::create(resolved);
  if (auto* st = std::get_if<Status>(&made)) {
    throw std::runtime_error("detector model: " + st->message);
  }
  return std::make_unique<detect::Detector>(std::move(std::get<detect::Detector>(made)));
}

ident::IdentifierConfig with_image_diagonal(ident::IdentifierConfig c, cv::Size size) {
  c.image_diagonal_px = std::hypot(size.width, size.height);  // C_max
  return c;
}

class Timer {
 public:
  Timer(FrameOutput& out, Step s) : out_(out), step_(s), start_(monotonic_now()) {}
  ~Timer() { out_.step_ns[static_cast<std::size_t>(step_)] = monotonic_now() - start_; }
  Timer(const Timer&) = delete;
  Timer& operator=(const Timer&) = delete;

 private:
  FrameOutput& out_;
  Step step_;
  TimeNs start_;
};

}  // namespace

const char* to_string(Step s) {
  switch (s) {
    case Step::kDetect: return "detect";
    case Step::kHeading: return "heading";
    case Step::kFoot: return "foot";
    case Step::kTeam: return "team";
    case Step::kGround: return "ground";
    case Step::kTrack: return "track";
    case Step::kIdentify: return "identify";
    case Step::kCount: break;
  }
  return "?";
}

const config::Section<HeadingStageConfig>& heading_stage_config_schema() {
  using H = HeadingStageConfig;
  static const auto s =
      config::Section<H>()
          .flag("enabled", &H::enabled,
                "false: no heading estimation (identification by position only)")
          .text("model_path", &H::model_path, "prefix of PREFIX.svm + PREFIX.yaml")
          .section("filter", &H::filter, heading::heading_filter_config_schema(),
                   "per-tracklet temporal heading filter (heading/filter.hpp; "
                   "docs/heading_foot_geometry.md)");
  return s;
}

HeadingStageConfig parse_heading_stage_config(const config::Map& m) {
  return heading_stage_config_schema().parse(m);
}

ProcessorConfig parse_processor_config(const config::Map& root) {
  ProcessorConfig c;
  c.detector = detect::parse_detector_config(root.map("detector"));
  c.size_gate = detect::parse_size_gate_config(root.map("size_gate"));
  c.heading = parse_heading_stage_config(root.map("heading"));
  c.foot = foot::parse_foot_config(root.map("foot"));
  c.team = team::parse_team_config(root.map("team"));
  c.camera = geometry::parse_camera_config(root.map("camera"));
  c.tracker = track::parse_tracker_config(root.map("tracker"));
  c.identifier = ident::parse_identifier_config(root.map("identifier"));
  return c;
}

std::vector<int> StoreLookup::robots() const { return ids_.empty() ? store_.robots() : ids_; }

std::optional<double> StoreLookup::heading_at(int robot_id, TimeNs t) const {
  return store_.heading_at(robot_id, t);
}

bool StoreLookup::is_stale(int robot_id, TimeNs now) const { return store_.is_stale(robot_id, now); }

FrameProcessor::FrameProcessor(const ProcessorConfig& cfg, cv::Size image_size)
    : cfg_(cfg),
      detector_(load_detector(cfg.detector)),
      heading_filters_(cfg.heading.filter),
      foot_(cfg.foot),
      teams_(cfg.team),
      camera_(load_camera(cfg.camera)),
      observer_heading_rad_(cfg.camera.observer_heading_rad),
      tracker_(cfg.tracker, image_size),
      identifier_(with_image_diagonal(cfg.identifier, image_size)) {
  if (cfg.heading.enabled) {
    heading_ = std::make_unique<heading::HeadingEstimator>(
        heading::HeadingEstimator::load(resolve_data_path(cfg.heading.model_path)));
  }
}

void FrameProcessor::process(const cv::Mat& bgr, TimeNs stamp,
                             const ident::HeadingLookup& headings, FrameOutput& out) {
  out.stamp_ns = stamp;
  detect(bgr, out);
  estimate_headings(bgr, out);
  refine_feet(bgr, out);
  read_team_markers(bgr, out);
  locate(out);
  track(stamp, out);
  identify(headings, stamp, out);
}

void FrameProcessor::detect(const cv::Mat& bgr, FrameOutput& out) {
  Timer t(out, Step::kDetect);
  detector_->detect(bgr, out.observations);
  out.size_rejected = 0;
  if (!cfg_.size_gate.enabled) return;
  const auto rejected = [&](const Observation& obs) {
    const detect::BoxSize v = detect::judge_box_size(obs.box, camera_, bgr.rows, cfg_.size_gate);
    return v == detect::BoxSize::kTooShort || v == detect::BoxSize::kTooTall;
  };
  const auto first = std::remove_if(out.observations.begin(), out.observations.end(), rejected);
  out.size_rejected = static_cast<int>(out.observations.end() - first);
  out.observations.erase(first, out.observations.end());
  size_rejected_total_ += static_cast<std::uint64_t>(out.size_rejected);
}

void FrameProcessor::estimate_headings(const cv::Mat& bgr, FrameOutput& out) {
  Timer t(out, Step::kHeading);
  raw_headings_.clear();
  if (!heading_) return;
  raw_headings_.resize(out.observations.size());
  for (std::size_t i = 0; i < out.observations.size(); ++i) {
    heading_->estimate(bgr, out.observations[i], &raw_headings_[i]);
  }
}

void FrameProcessor::refine_feet(const cv::Mat& bgr, FrameOutput& out) {
  Timer t(out, Step::kFoot);
  foot_.observe_frame(bgr);
  std::vector<cv::Rect2f> boxes;
  boxes.reserve(out.observations.size());
  for (const Observation& obs : out.observations) boxes.push_back(obs.box);
  for (Observation& obs : out.observations) foot_.refine(bgr, obs, boxes);
}

void FrameProcessor::read_team_markers(const cv::Mat& bgr, FrameOutput& out) {
  Timer t(out, Step::kTeam);
  if (!cfg_.team.enabled) return;
  const double field_hue_deg = 2.0 * foot_.field().hue_centre;  // OpenCV hue units -> deg
  for (Observation& obs : out.observations) {
    const team::MarkerReading r = team::read_marker(bgr, obs.box, field_hue_deg, cfg_.team);
    obs.marker_status = r.status;
    obs.marker_fraction = static_cast<float>(r.marker_fraction);
  }
}

namespace {

/// The tracklet's newest sample when a detection was associated at `stamp`, else null.
track::TrackletSample* detected_at(track::Tracklet& t, TimeNs stamp) {
  if (t.history.empty()) return nullptr;
  track::TrackletSample& now = t.history.front();
  return now.detected && now.stamp_ns == stamp ? &now : nullptr;
}

std::vector<int> ids_of(const std::vector<track::Tracklet>& tracklets) {
  std::vector<int> ids;
  ids.reserve(tracklets.size());
  for (const track::Tracklet& t : tracklets) ids.push_back(t.id);
  return ids;
}

}  // namespace

void FrameProcessor::judge_teams(TimeNs stamp, FrameOutput& out) {
  if (!cfg_.team.enabled) return;
  for (track::Tracklet& t : out.tracklets) {
    if (const track::TrackletSample* now = detected_at(t, stamp)) {
      teams_.observe(t.id, now->obs.marker_status);
    }
    t.team = teams_.verdict(t.id);
  }
  teams_.retain(ids_of(out.tracklets));
}

void FrameProcessor::locate(FrameOutput& out) {
  Timer t(out, Step::kGround);
  for (Observation& obs : out.observations) {
    camera_.locate(obs, observer_heading_rad_, cfg_.camera.foot_to_centre_m,
                   cfg_.camera.ground_column, cfg_.camera.foot_to_centre_cos_m);
  }
}

void FrameProcessor::track(TimeNs stamp, FrameOutput& out) {
  Timer t(out, Step::kTrack);
  out.tracklets = tracker_.update(out.observations, stamp);
  filter_headings(stamp, out);
  judge_teams(stamp, out);
}

void FrameProcessor::filter_headings(TimeNs stamp, FrameOutput& out) {
  if (!heading_ || !cfg_.heading.filter.enabled) return;
  for (track::Tracklet& t : out.tracklets) {
    track::TrackletSample* sample = detected_at(t, stamp);
    if (sample == nullptr || !sample->obs.has_heading) continue;
    track::TrackletSample& now = *sample;
    const auto j = static_cast<std::size_t>(now.obs_index);  // this frame's observation
    if (now.obs_index < 0 || j >= raw_headings_.size()) continue;
    Observation& o = out.observations[j];
    const double bearing =
        o.ground_status == GroundStatus::kValid ? o.bearing_rad : camera_.bearing(o.foot_px);
    const heading::FilteredHeading f = heading_filters_.update(
        t.id, stamp, raw_headings_[j], observer_heading_rad_ + bearing, 1.0);
    const track::HeadingAmendment h{f.rel_heading_rad, f.abs_heading_rad, f.confidence};
    track::apply_heading(h, o);
    track::apply_heading(h, now.obs);  // this frame's copy; the tracker keeps it for later frames
    (void)tracker_.amend_newest_heading(t.id, stamp, h);
  }
  heading_filters_.retain(ids_of(out.tracklets));
}

void FrameProcessor::identify(const ident::HeadingLookup& headings, TimeNs stamp,
                              FrameOutput& out) {
  Timer t(out, Step::kIdentify);
  out.robots = identifier_.update(out.tracklets, headings, stamp);
}

void FrameProcessor::set_tunables(const ProcessorConfig& cfg) {
  foot_ = foot::FootDetector(cfg.foot);
  teams_.set_config(cfg.team);
  tracker_.set_config(cfg.tracker);
  cfg_ = cfg;
}

void FrameProcessor::set_camera_pose(const geometry::CameraPose& pose,
                                     double observer_heading_rad) {
  camera_.set_pose(pose);
  observer_heading_rad_ = observer_heading_rad;
}

}  // namespace twinsight::pipeline
