#include "twinsight/track/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "twinsight/track/assignment.hpp"

namespace twinsight::track {
namespace {

cv::Point2f centre(const cv::Rect2f& b) {
  return {b.x + 0.5F * b.width, b.y + 0.5F * b.height};
}

cv::Rect2f box_at(const cv::Point2f& c, const cv::Size2f& s) {
  return {c.x - 0.5F * s.width, c.y - 0.5F * s.height, s.width, s.height};
}

double iou(const cv::Rect2f& a, const cv::Rect2f& b) {
  const float inter = (a & b).area();
  const float uni = a.area() + b.area() - inter;
  return uni > 0.0F ? static_cast<double>(inter / uni) : 0.0;
}

/// Reads `px_key` into `px` or `rel_key` into `rel`; both present is an error.
void read_length(const config::Map& m, const char* px_key, double& px, double px_min,
                 double px_max, const char* rel_key, std::optional<double>& rel, double rel_min,
                 double rel_max) {
  if (m.has(px_key) && m.has(rel_key)) {
    m.fail(rel_key, std::string("either ") + px_key + " or " + rel_key + ", not both");
  }
  m.read(px_key, px, px_min, px_max);
  if (m.has(rel_key)) {
    double v = 0.0;
    m.read(rel_key, v, rel_min, rel_max);
    rel = v;
  }
}

/// max_misses_frames or max_lost_s (not both), which also sets c.deletion.
void read_deletion(const config::Map& m, TrackerConfig& c) {
  if (m.has("max_misses_frames") && m.has("max_lost_s")) {
    m.fail("max_lost_s", "either max_misses_frames or max_lost_s, not both");
  }
  m.read("max_misses_frames", c.max_misses_frames, 0, 100000);
  if (m.has("max_lost_s")) {
    m.read("max_lost_s", c.max_lost_s, 0.0, 3600.0);
    c.deletion = DeletionRule::kLostTime;
  }
}

}  // namespace

TrackerConfig resolve_lengths(TrackerConfig c, cv::Size image_size) {
  const double h = image_size.height;
  const ImageHeightLengths& r = c.image_heights;
  if (r.max_distance) c.max_distance_px = *r.max_distance * h;
  if (r.lazy_init_radius) c.lazy_init_radius_px = *r.lazy_init_radius * h;
  if (r.measurement_noise) c.noise.measurement_noise_px = *r.measurement_noise * h;
  if (r.jerk_psd) c.noise.jerk_psd_px2_s5 = *r.jerk_psd * h * h;
  if (r.initial_velocity_std) c.noise.initial_velocity_std_px_s = *r.initial_velocity_std * h;
  if (r.initial_acceleration_std) {
    c.noise.initial_acceleration_std_px_s2 = *r.initial_acceleration_std * h;
  }
  return c;
}

bool lost_too_long(int misses, TimeNs since_hit_ns, const TrackerConfig& config) {
  if (config.deletion == DeletionRule::kLostTime) {
    return since_hit_ns > from_seconds(config.max_lost_s);
  }
  return misses > config.max_misses_frames;
}

namespace {

const config::Choices<AssociationCost> kAssociationCosts = {
    {"centre", AssociationCost::kCentreDistance}, {"centre_iou", AssociationCost::kCentreIou}};

/// A length given in pixels (`px_key`) or in image heights (`rel_key`), not both.
template <typename Px, typename Rel>
void add_length(config::Section<TrackerConfig>& s, const char* px_key, Px px, double px_min,
                double px_max, const char* rel_key, Rel rel, double rel_min, double rel_max,
                const std::string& unit, const std::string& doc) {
  s.custom(
      px_key,
      [=](const config::Map& m, TrackerConfig& c) {
        read_length(m, px_key, px(c), px_min, px_max, rel_key, rel(c), rel_min, rel_max);
      },
      [=](const TrackerConfig& c) { return config::format_value(px(c)); },
      config::range_text(px_min, px_max), unit,
      doc + " (or " + rel_key + " " + config::range_text(rel_min, rel_max) +
          ", in image heights; not both)");
}

void add_association_keys(config::Section<TrackerConfig>& s) {
  using T = TrackerConfig;
  s.choice("cost", &T::cost, kAssociationCosts, "centre (the paper) or centre_iou");
  add_length(
      s, "max_distance_px", [](auto& c) -> auto& { return c.max_distance_px; }, 0.0, 1e5,
      "max_distance_image_heights", [](auto& c) -> auto& { return c.image_heights.max_distance; },
      0.0, 100.0, "pixels", "D_max");
  s.number("max_distance_height_ratio", &T::max_distance_height_ratio, 0.0, 100.0, "",
           "D_max grows with the box: max(max_distance_px, this x box height) (0 = off)")
      .number("min_iou", &T::min_iou, 0.0, 1.0, "", "centre_iou only: pairs below are rejected")
      .number("min_hits_frames", &T::min_hits_frames, 1, 1000, "frames",
              "lazy initialisation near an existing tracklet")
      .number("min_hits_far_frames", &T::min_hits_far_frames, 1, 1000, "frames",
              "initialisation elsewhere (1 = greedy)");
  add_length(
      s, "lazy_init_radius_px", [](auto& c) -> auto& { return c.lazy_init_radius_px; }, 0.0,
      1e5, "lazy_init_radius_image_heights",
      [](auto& c) -> auto& { return c.image_heights.lazy_init_radius; }, 0.0, 100.0, "pixels",
      "\"near\" for lazy initialisation");
  s.custom(
      "max_misses_frames", read_deletion,
      [](const T& c) { return config::format_value(c.max_misses_frames); },
      config::range_text(0, 100000), "frames",
      "lazy deletion (or max_lost_s [0, 3600], s: deleted when last associated longer ago "
      "than this; not both)");
}

void add_filter_keys(config::Section<TrackerConfig>& s) {
  using T = TrackerConfig;
  s.number("buffer_length_frames", &T::buffer_length_frames, 1, 100000, "frames",
           "T_pos / T_rot length")
      .number("min_detection_score", &T::min_detection_score, -1e9F, 1e9F, "",
              "detections below are ignored")
      .number("size_smoothing", &T::size_smoothing, 1e-3, 1.0, "",
              "box size EMA weight of the newest detection")
      .number("max_dt_s", &T::max_dt_s, 1e-6, 3600.0, "s",
              "prediction step clamp (stalls, clock jumps)");
  add_length(
      s, "jerk_psd_px2_s5", [](auto& c) -> auto& { return c.noise.jerk_psd_px2_s5; }, 0.0, 1e12,
      "jerk_psd_image_heights2_s5", [](auto& c) -> auto& { return c.image_heights.jerk_psd; },
      0.0, 1e6, "px^2/s^5", "process noise (white jerk PSD)");
  add_length(
      s, "measurement_noise_px", [](auto& c) -> auto& { return c.noise.measurement_noise_px; },
      1e-3, 1e4, "measurement_noise_image_heights",
      [](auto& c) -> auto& { return c.image_heights.measurement_noise; }, 1e-6, 10.0, "pixels",
      "box centre noise");
  add_length(
      s, "initial_velocity_std_px_s",
      [](auto& c) -> auto& { return c.noise.initial_velocity_std_px_s; }, 0.0, 1e6,
      "initial_velocity_std_image_heights_s",
      [](auto& c) -> auto& { return c.image_heights.initial_velocity_std; }, 0.0, 1e3, "px/s",
      "initial velocity std");
  add_length(
      s, "initial_acceleration_std_px_s2",
      [](auto& c) -> auto& { return c.noise.initial_acceleration_std_px_s2; }, 0.0, 1e7,
      "initial_acceleration_std_image_heights_s2",
      [](auto& c) -> auto& { return c.image_heights.initial_acceleration_std; }, 0.0, 1e4,
      "px/s^2", "initial acceleration std");
}

}  // namespace

const config::Section<TrackerConfig>& tracker_config_schema() {
  static const auto s = [] {
    config::Section<TrackerConfig> s;
    add_association_keys(s);
    add_filter_keys(s);
    s.note("Lengths in image heights (a fraction of the image height) fit any image size;")
        .note("config/track_mot.yaml uses them.");
    return s;
  }();
  return s;
}

TrackerConfig parse_tracker_config(const config::Map& m) {
  return tracker_config_schema().parse(m);
}

void apply_heading(const HeadingAmendment& h, Observation& obs) {
  obs.rel_heading_rad = h.rel_heading_rad;
  obs.heading_confidence = h.confidence;
  if (obs.ground_status == GroundStatus::kValid) obs.abs_heading_rad = h.abs_heading_rad;
}

const char* to_string(AmendResult r) {
  switch (r) {
    case AmendResult::kAmended: return "amended";
    case AmendResult::kUnknownTrack: return "unknown_track";
    case AmendResult::kNoSample: return "no_sample";
    case AmendResult::kNoHeading: return "no_heading";
  }
  return "?";
}

Tracker::Tracker(TrackerConfig config, cv::Size image_size)
    : image_size_(image_size),
      config_(resolve_lengths(std::move(config), image_size)),
      c_max_px_(std::hypot(static_cast<double>(image_size.width),
                           static_cast<double>(image_size.height))) {
  if (image_size.width <= 0 || image_size.height <= 0) {
    throw std::invalid_argument("track::Tracker: image size must be positive, got " +
                                std::to_string(image_size.width) + "x" +
                                std::to_string(image_size.height));
  }
}

AmendResult Tracker::amend_newest_heading(int id, TimeNs stamp, const HeadingAmendment& h) {
  // tracklets_ is sorted by id (new ids are appended, removal keeps the order).
  const auto it = std::lower_bound(tracklets_.begin(), tracklets_.end(), id,
                                   [](const Tracklet& t, int v) { return t.id < v; });
  if (it == tracklets_.end() || it->id != id) return AmendResult::kUnknownTrack;
  if (it->history.empty()) return AmendResult::kNoSample;
  TrackletSample& now = it->history.front();
  if (!now.detected || now.stamp_ns != stamp) return AmendResult::kNoSample;
  if (!now.obs.has_heading) return AmendResult::kNoHeading;
  apply_heading(h, now.obs);
  return AmendResult::kAmended;
}

void Tracker::set_config(const TrackerConfig& config) {
  pending_ = resolve_lengths(config, image_size_);
  has_pending_ = true;
}

double Tracker::advance_clock(TimeNs stamp) {
  double dt_s = 0.0;
  if (has_stamp_) {
    if (stamp <= last_stamp_) {
      ++stats_.non_monotonic_stamps;
    } else {
      dt_s = std::min(to_seconds(stamp - last_stamp_), config_.max_dt_s);
    }
  }
  if (!has_stamp_ || stamp > last_stamp_) last_stamp_ = stamp;
  has_stamp_ = true;
  return dt_s;
}

std::vector<int> Tracker::usable_detections(const std::vector<Observation>& detections) {
  std::vector<int> det;
  det.reserve(detections.size());
  for (int j = 0; j < static_cast<int>(detections.size()); ++j) {
    const Observation& o = detections[j];
    ++stats_.detections;
    if (o.score < config_.min_detection_score || !(o.box.width > 0.0F) ||
        !(o.box.height > 0.0F)) {
      ++stats_.ignored_detections;
      continue;
    }
    det.push_back(j);
  }
  return det;
}

void Tracker::predict_all(double dt_s) {
  for (std::size_t i = 0; i < tracklets_.size(); ++i) {
    filters_[i].predict(dt_s, config_.noise);
    Tracklet& t = tracklets_[i];
    const Eigen::Vector2d p = filters_[i].position_px();
    t.pos_px = {static_cast<float>(p.x()), static_cast<float>(p.y())};
    t.box = box_at(t.pos_px, sizes_[i]);
    ++t.age_frames;
  }
}

std::vector<int> Tracker::associate(const std::vector<Observation>& detections,
                                    const std::vector<int>& det) const {
  const TrackerConfig& cfg = config_;
  const auto n = static_cast<int>(tracklets_.size());
  const auto m = static_cast<int>(det.size());
  std::vector<int> det_of(n, -1);
  if (n == 0 || m == 0) return det_of;
  constexpr double kInvalidIou = 1e6;
  const double invalid = cfg.cost == AssociationCost::kCentreDistance ? c_max_px_ : kInvalidIou;
  Eigen::MatrixXd cost(n, m);
  Eigen::MatrixXi valid = Eigen::MatrixXi::Zero(n, m);
  for (int i = 0; i < n; ++i) {
    const Tracklet& t = tracklets_[i];
    const double gate =
        std::max(cfg.max_distance_px, cfg.max_distance_height_ratio * sizes_[i].height);
    for (int j = 0; j < m; ++j) {
      const cv::Rect2f& b = detections[det[j]].box;
      const cv::Point2f c = centre(b);
      const double d = std::hypot(static_cast<double>(c.x - t.pos_px.x),
                                  static_cast<double>(c.y - t.pos_px.y));
      bool ok = d < gate;
      double value = d;
      if (cfg.cost == AssociationCost::kCentreIou) {
        const double ov = iou(t.box, b);
        ok = ok && ov >= cfg.min_iou;
        value = d / std::max(1.0F, sizes_[i].height) + (1.0 - ov);
      }
      valid(i, j) = ok ? 1 : 0;
      cost(i, j) = ok ? value : invalid;
    }
  }
  const std::vector<int> a = solve_assignment(cost);
  for (int i = 0; i < n; ++i) {
    if (a[i] >= 0 && valid(i, a[i]) != 0) det_of[i] = a[i];
  }
  return det_of;
}

void Tracker::update_existing(const std::vector<Observation>& detections,
                              const std::vector<int>& det, const std::vector<int>& det_of,
                              TimeNs stamp) {
  const TrackerConfig& cfg = config_;
  for (std::size_t i = 0; i < det_of.size(); ++i) {
    Tracklet& t = tracklets_[i];
    TrackletSample s;
    s.stamp_ns = stamp;
    if (det_of[i] >= 0) {
      const Observation& o = detections[det[det_of[i]]];
      const cv::Point2f c = centre(o.box);
      filters_[i].update({c.x, c.y}, cfg.noise);
      const auto w = static_cast<float>(cfg.size_smoothing);
      sizes_[i] = {w * o.box.width + (1.0F - w) * sizes_[i].width,
                   w * o.box.height + (1.0F - w) * sizes_[i].height};
      ++t.hits;
      t.misses = 0;
      last_hit_ns_[i] = stamp;
      ++stats_.associations;
      if (t.state == TrackletState::kTentative) {
        if (t.hits >= hits_needed_[i]) t.state = TrackletState::kConfirmed;
      } else {
        t.state = TrackletState::kConfirmed;
      }
      s.detected = true;
      s.obs = o;
      s.obs_index = det[det_of[i]];
    } else {
      ++t.misses;
      if (t.state == TrackletState::kTentative ||
          lost_too_long(t.misses, stamp - last_hit_ns_[i], cfg)) {
        t.state = TrackletState::kDeleted;
      } else {
        t.state = TrackletState::kLost;
      }
    }
    const Eigen::Vector2d p = filters_[i].position_px();
    const Eigen::Vector2d v = filters_[i].velocity_px_s();
    t.pos_px = {static_cast<float>(p.x()), static_cast<float>(p.y())};
    t.vel_px_s = {static_cast<float>(v.x()), static_cast<float>(v.y())};
    t.box = box_at(t.pos_px, sizes_[i]);
    s.pos_px = t.pos_px;
    t.history.push_front(s);
  }
}

void Tracker::create_tracklets(const std::vector<Observation>& detections,
                               const std::vector<int>& det, const std::vector<char>& det_used,
                               int n_existing, TimeNs stamp) {
  const TrackerConfig& cfg = config_;
  for (std::size_t j = 0; j < det.size(); ++j) {
    if (det_used[j] != 0) continue;
    const Observation& o = detections[det[j]];
    const cv::Point2f c = centre(o.box);
    bool near = false;
    for (int i = 0; i < n_existing && !near; ++i) {
      if (tracklets_[i].state == TrackletState::kDeleted) continue;
      near = std::hypot(static_cast<double>(c.x - tracklets_[i].pos_px.x),
                        static_cast<double>(c.y - tracklets_[i].pos_px.y)) <
             cfg.lazy_init_radius_px;
    }
    Tracklet t;
    t.id = next_id_++;
    const int needed = near ? cfg.min_hits_frames : cfg.min_hits_far_frames;
    t.hits = 1;
    t.state = t.hits >= needed ? TrackletState::kConfirmed : TrackletState::kTentative;
    t.pos_px = c;
    t.box = o.box;
    t.age_frames = 0;
    TrackletSample s;
    s.stamp_ns = stamp;
    s.detected = true;
    s.pos_px = c;
    s.obs = o;
    s.obs_index = det[j];
    t.history.push_front(s);
    ConstantAccelerationKalman f;
    f.init({c.x, c.y}, cfg.noise);
    tracklets_.push_back(std::move(t));
    filters_.push_back(f);
    sizes_.push_back(o.box.size());
    hits_needed_.push_back(needed);
    last_hit_ns_.push_back(stamp);
    ++stats_.created;
  }
}

void Tracker::trim_and_remove_deleted() {
  std::size_t out = 0;
  for (std::size_t i = 0; i < tracklets_.size(); ++i) {
    Tracklet& t = tracklets_[i];
    while (static_cast<int>(t.history.size()) > config_.buffer_length_frames) {
      t.history.pop_back();
    }
    if (t.state == TrackletState::kDeleted) {
      ++stats_.deleted;
      continue;
    }
    if (out != i) {
      tracklets_[out] = std::move(tracklets_[i]);
      filters_[out] = filters_[i];
      sizes_[out] = sizes_[i];
      hits_needed_[out] = hits_needed_[i];
      last_hit_ns_[out] = last_hit_ns_[i];
    }
    ++out;
  }
  tracklets_.resize(out);
  filters_.resize(out);
  sizes_.resize(out);
  hits_needed_.resize(out);
  last_hit_ns_.resize(out);
}

const std::vector<Tracklet>& Tracker::update(const std::vector<Observation>& detections,
                                             TimeNs stamp) {
  if (has_pending_) {
    config_ = pending_;
    has_pending_ = false;
  }
  ++stats_.updates;
  const double dt_s = advance_clock(stamp);
  const std::vector<int> det = usable_detections(detections);
  predict_all(dt_s);
  const std::vector<int> det_of = associate(detections, det);
  std::vector<char> det_used(det.size(), 0);
  for (const int j : det_of) {
    if (j >= 0) det_used[j] = 1;
  }
  const auto n_existing = static_cast<int>(tracklets_.size());
  update_existing(detections, det, det_of, stamp);
  create_tracklets(detections, det, det_used, n_existing, stamp);
  // Order by id is kept: new ids are appended.
  trim_and_remove_deleted();
  return tracklets_;
}

}  // namespace twinsight::track
