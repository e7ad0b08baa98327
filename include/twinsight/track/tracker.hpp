// The low-level tracklet layer (docs/tracking.md): one constant-acceleration
// Kalman filter per tracklet on the box centre, Hungarian association on
//   C_ij = ||p_i - d_j||  if < D_max,  else C_max (image diagonal),
// greedy initialisation with lazy initialisation near existing tracklets, and
// lazy deletion. Lifecycle per update:
//   new detection far from every tracklet  -> tracklet, confirmed after
//                                             min_hits_far_frames (1 = greedy, the paper)
//   new detection within lazy_init_radius_px of a live tracklet
//                                           -> kTentative, confirmed after
//                                             min_hits_frames consecutive hits
//   kTentative missed once                  -> kDeleted
//   kConfirmed / kLost missed               -> kLost; kDeleted after more than
//                                             max_misses_frames consecutive misses, or
//                                             more than max_lost_s since the last hit
//                                             (DeletionRule)
// Lengths may be given in image heights instead of pixels (ImageHeightLengths),
// so that one config holds across image sizes; the tracker resolves them for
// its image size (resolve_lengths).
// Deleted tracklets are dropped before update() returns.
// Owned by the pipeline thread (thread-compatible; no internal locking).
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core/types.hpp>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/observation.hpp"
#include "twinsight/core/time.hpp"
#include "twinsight/track/kalman.hpp"
#include "twinsight/track/tracklet.hpp"

namespace twinsight::track {

enum class AssociationCost : std::uint8_t {
  kCentreDistance,  ///< The paper: Euclidean distance of predicted and detected centres.
  /// Centre distance normalised by the tracklet's box height, plus (1 - IoU) of the
  /// predicted box and the detection; gated by max_distance_px and min_iou.
  kCentreIou,
};

/// When a kLost tracklet is deleted (lazy deletion); lost_too_long() is the rule.
enum class DeletionRule : std::uint8_t {
  kMissedFrames,  ///< More than max_misses_frames consecutive misses (key max_misses_frames).
  kLostTime,      ///< More than max_lost_s since the last association (key max_lost_s).
};

/// Lengths in units of the image height (a fraction of it; per second powers as
/// in the key names) that replace the pixel fields named beside them once the
/// image size is known (resolve_lengths). Absent: the pixel key holds.
struct ImageHeightLengths {
  std::optional<double> max_distance;        ///< key max_distance_image_heights
  std::optional<double> lazy_init_radius;    ///< key lazy_init_radius_image_heights
  std::optional<double> measurement_noise;   ///< key measurement_noise_image_heights
  std::optional<double> jerk_psd;            ///< key jerk_psd_image_heights2_s5 (H^2/s^5)
  std::optional<double> initial_velocity_std;      ///< key initial_velocity_std_image_heights_s
  std::optional<double> initial_acceleration_std;  ///< key initial_acceleration_std_image_heights_s2
};

struct TrackerConfig {
  AssociationCost cost = AssociationCost::kCentreDistance;  ///< key cost: centre | centre_iou
  double max_distance_px = 80.0;       ///< D_max.
  /// D_max grows with the box: max(max_distance_px, this * box height). 0 = off (the paper).
  double max_distance_height_ratio = 0.0;
  double min_iou = 0.0;                ///< kCentreIou only: reject pairs below this IoU.
  int min_hits_frames = 3;             ///< Lazy initialisation near existing tracklets.
  int min_hits_far_frames = 1;         ///< Initialisation elsewhere (1 = greedy).
  double lazy_init_radius_px = 100.0;  ///< "Near" for lazy initialisation.
  DeletionRule deletion = DeletionRule::kMissedFrames;  ///< Set by the key given (not both).
  int max_misses_frames = 10;          ///< Lazy deletion, kMissedFrames.
  double max_lost_s = 0.2;             ///< Lazy deletion, kLostTime.
  int buffer_length_frames = 30;       ///< Tracklet::history length (T_pos / T_rot).
  float min_detection_score = -1e9F;   ///< Detections below are ignored.
  double size_smoothing = 0.6;         ///< Box size EMA weight of the newest detection, (0, 1].
  double max_dt_s = 1.0;               ///< Prediction step clamp (stalls, clock jumps).
  KalmanNoise noise;  ///< keys jerk_psd_px2_s5, measurement_noise_px, initial_*_std_*.
  /// Lengths in image heights; each key excludes its pixel key.
  ImageHeightLengths image_heights;
};

/// Reads the keys above (names as the fields) from `m` and calls m.finish().
/// A pixel key and its image-height key, or max_misses_frames and max_lost_s,
/// together are an error naming both.
TrackerConfig parse_tracker_config(const config::Map& m);
/// The `tracker:` section's keys.
const config::Section<TrackerConfig>& tracker_config_schema();

/// `config` with every length of config.image_heights converted to its pixel
/// field for an image `image_size.height` px high (x H; jerk x H^2); the others
/// unchanged. Idempotent.
TrackerConfig resolve_lengths(TrackerConfig config, cv::Size image_size);

/// The lazy-deletion rule for a tracklet that has missed `misses` consecutive
/// frames and was last associated `since_hit_ns` ago (by config.deletion).
bool lost_too_long(int misses, TimeNs since_hit_ns, const TrackerConfig& config);

/// A heading that replaces the one a tracklet's newest sample holds (the
/// per-tracklet heading filter's output, heading/filter.hpp). Plain data.
struct HeadingAmendment {
  double rel_heading_rad = 0.0;  ///< Replaces Observation::rel_heading_rad.
  double abs_heading_rad = 0.0;  ///< Replaces abs_heading_rad where ground_status is kValid.
  double confidence = 0.0;       ///< Replaces heading_confidence, [0, 1].
};

/// Writes `h` into `obs` (rel heading and confidence; the absolute heading only
/// where obs.ground_status == kValid, the only case it is defined).
void apply_heading(const HeadingAmendment& h, Observation& obs);

enum class AmendResult : std::uint8_t {
  kAmended,       ///< The newest sample now holds the amended heading.
  kUnknownTrack,  ///< No live tracklet has this id.
  kNoSample,      ///< The newest sample is not a detection at this stamp (or no sample).
  kNoHeading,     ///< The newest sample's detection has no heading (has_heading false).
};
const char* to_string(AmendResult r);

/// Per-update counters (cumulative since construction).
struct TrackerStats {
  std::uint64_t updates = 0;
  std::uint64_t detections = 0;
  std::uint64_t ignored_detections = 0;  ///< Below min_detection_score or empty box.
  std::uint64_t associations = 0;
  std::uint64_t created = 0;
  std::uint64_t deleted = 0;
  std::uint64_t non_monotonic_stamps = 0;  ///< Stamps not after the previous one (dT = 0).
};

class Tracker {
 public:
  Tracker(TrackerConfig config, cv::Size image_size);

  /// Advances every tracklet to `stamp` (dT from the previous update), associates
  /// `detections`, runs the lifecycle, and returns the live tracklets (not
  /// kDeleted), sorted by id. The reference stays valid until the next call.
  const std::vector<Tracklet>& update(const std::vector<Observation>& detections, TimeNs stamp);

  /// Amends, in the tracker's own state, the heading of tracklet `id`'s newest
  /// sample (history.front(), which must be a detection made at `stamp`) with
  /// apply_heading(), so that tracklets() and the results of later update()s
  /// carry it. Nothing else changes. Call it between update()s; references from
  /// update() see the change.
  AmendResult amend_newest_heading(int id, TimeNs stamp, const HeadingAmendment& h);

  /// Takes effect from the next update() (resolve_lengths for this tracker's
  /// image size); existing filters keep their state.
  void set_config(const TrackerConfig& config);

  [[nodiscard]] const std::vector<Tracklet>& tracklets() const { return tracklets_; }
  /// The config in use, lengths resolved (resolve_lengths).
  [[nodiscard]] const TrackerConfig& config() const { return config_; }
  [[nodiscard]] const TrackerStats& stats() const { return stats_; }
  /// C_max: the image diagonal, px.
  [[nodiscard]] double c_max_px() const { return c_max_px_; }

 private:
  /// dT since the previous update in s (0 for the first or a non-increasing stamp), clamped.
  double advance_clock(TimeNs stamp);
  /// Indices of the detections that pass min_detection_score and have a box.
  std::vector<int> usable_detections(const std::vector<Observation>& detections);
  void predict_all(double dt_s);
  /// Per tracklet, the index into `det` of its detection, or -1.
  [[nodiscard]] std::vector<int> associate(const std::vector<Observation>& detections,
                                           const std::vector<int>& det) const;
  /// Filter update, size, hits and lifecycle of the tracklets that existed before this update.
  void update_existing(const std::vector<Observation>& detections, const std::vector<int>& det,
                       const std::vector<int>& det_of, TimeNs stamp);
  /// New tracklets from the detections no tracklet took (greedy or lazy initialisation).
  void create_tracklets(const std::vector<Observation>& detections, const std::vector<int>& det,
                        const std::vector<char>& det_used, int n_existing, TimeNs stamp);
  /// History to buffer_length_frames; kDeleted tracklets removed, order kept.
  void trim_and_remove_deleted();

  cv::Size image_size_;
  TrackerConfig config_;
  TrackerConfig pending_;
  bool has_pending_ = false;
  double c_max_px_;
  std::vector<Tracklet> tracklets_;
  std::vector<ConstantAccelerationKalman> filters_;  // parallel to tracklets_
  std::vector<cv::Size2f> sizes_;                    // smoothed box size, parallel
  std::vector<int> hits_needed_;                     // hits to confirm, parallel
  std::vector<TimeNs> last_hit_ns_;                  // stamp of the last association, parallel
  int next_id_ = 0;
  TimeNs last_stamp_ = 0;
  bool has_stamp_ = false;
  TrackerStats stats_;
};

}  // namespace twinsight::track
