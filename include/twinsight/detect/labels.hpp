// Labelled images for the detector trainer: from sequences
// (docs/sequence_format.md), a plain CSV and the TORSO-21 annotations.yaml
// layout (docs/detector.md). Loading throws std::runtime_error naming the
// file (offline use only). Thread-compatible.
#pragma once
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace twinsight::detect {

/// What a labelled box holds, for the detector trainer.
enum class BoxLabel : std::uint8_t {
  kRobot,   ///< Upright robot: a positive; windows overlapping it are not negatives.
  kFallen,  ///< Fallen/sitting robot: a negative for the cascade (mined on purpose).
  kIgnore,  ///< Don't care (a region nobody labelled reliably: a robot half out of the
            ///< picture, a human in a robot-like pose, a blurred crowd): neither a positive
            ///< nor a negative; negative mining skips every window overlapping_ignore() it.
};

struct LabeledBox {
  cv::Rect2f box;                 ///< Pixels, x,y top-left.
  double visible_fraction = 1.0;  ///< 1 when the source does not say.
  BoxLabel label = BoxLabel::kRobot;
};

/// A negative window's robot box touches an ignore box when either contains the other's
/// centre: a small window inside a large ignore region, or a large window around a small
/// one. (An IoU test would let both through.)
bool overlaps_ignore(const cv::Rect2f& window_box, const cv::Rect2f& ignore_box);

struct LabeledImage {
  std::string path;  ///< Image file (loaded on demand) ...
  cv::Mat bgr;       ///< ... or the image itself (synthetic data).
  std::vector<LabeledBox> robots;  ///< Every robot in the image (windows away from them are negatives).

  /// The image, BGR (loads `path` when `bgr` is empty; empty Mat if unreadable).
  [[nodiscard]] cv::Mat image() const;
};

/// CSV with header `image_path,x,y,w,h[,label]`; one row per robot; paths
/// relative to the CSV's folder; label robot (default) | fallen | ignore; a row
/// with w or h = 0 lists a robot-free image.
std::vector<LabeledImage> load_csv_labels(const std::string& csv_path);

/// One heading label of a CSV label file (docs/recording.md): a robot box with
/// rel_heading_rad, the heading relative to the camera ray (the heading trainer's label).
struct HeadingLabel {
  std::string image_path;  ///< Resolved like load_csv_labels' paths.
  cv::Rect2f box;
  double rel_heading_rad = 0.0;
};

/// The rows of a CSV label file (as load_csv_labels) that carry a non-empty
/// rel_heading_rad and are labelled robot (or not labelled); throws std::runtime_error naming the
/// file when the column is missing.
std::vector<HeadingLabel> load_csv_heading_labels(const std::string& csv_path);

/// TORSO-21 `annotations.yaml`: images: {name: {annotations: [{type: robot,
/// vector: [[x1,y1],[x2,y2]], in_image, concealed, ...}]}}; other types ignored;
/// concealed robots are `ignore` boxes (BoxLabel::kIgnore, visible_fraction 0.5); images
/// relative to the file's folder.
std::vector<LabeledImage> load_torso21_labels(const std::string& yaml_path);

/// Every `frame_step`-th frame of a sequence folder that has an image file,
/// with its gt.csv robots (visible ones only).
std::vector<LabeledImage> load_sequence_labels(const std::string& seq_dir, int frame_step);

}  // namespace twinsight::detect
