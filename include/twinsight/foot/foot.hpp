// Foot point: the lowest robot pixel near the bottom of a detector box,
// found by segmenting the field green (HSV) in a region around the box
// bottom, cleaning the non-green mask (erode, then dilate) and scanning
// horizontal lines upward from below for the first row with enough
// non-green pixels (docs/heading_foot_geometry.md). The field green comes from config
// (a hue window and saturation/value floors) and, when enabled, from the
// image itself: a hue histogram of the lower image region, followed slowly
// (exponential average per frame) since the light changes during a game.
// The pixels of the lowest rows are then decided by excess green against the
// grass just below (lowest_row.hpp; exg_lowest_row), which the HSV mask gets
// wrong at a sole's shadowed, blurred lower edge. When the field colour is
// unreliable, the foot is the box bottom, flagged FootStatus::kBoxBottom.
//
// Threading: FootDetector is owned by the pipeline thread; observe_frame()
// mutates the field-colour estimate, refine() is const (concurrent refine()
// calls on one frame are safe once observe_frame() has returned).
// Units: pixels; hue in OpenCV units [0, 180), saturation and value [0, 255].
#pragma once
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "twinsight/config/schema.hpp"
#include "twinsight/core/observation.hpp"

namespace twinsight::foot {

/// Config (YAML section `foot`). Plain data with defaults.
struct FootConfig {
  // Static field green (also the window the automatic estimate must lie in).
  int hue_min = 30;
  int hue_max = 90;
  int sat_min = 50;
  int val_min = 25;   ///< Low, so that shadows on the grass still count as green.
  int val_max = 255;
  // Automatic field-green estimate.
  bool auto_green = true;
  int auto_hue_halfwidth = 14;         ///< Green = estimated hue +- this.
  /// Saturation floor = max(sat_min, this * median S). High enough that a
  /// pixel at the soles' lower edge that is mostly dark sole blended with
  /// some (shadowed) grass keeps the grass's hue and much of its saturation
  /// (S is blind to darkening), is not taken for green.
  double auto_sat_fraction = 0.55;
  double auto_update_rate = 0.05;      ///< Exponential-average weight of each new frame.
  double auto_region_fraction = 0.5;   ///< Lower part of the image that is sampled.
  double min_field_fraction = 0.2;     ///< Sampled pixels that must be green to trust the estimate.
  // Segmentation and scan.
  int morph_kernel_px = 3;                ///< Erode-then-dilate kernel (0 = none).
  double roi_margin_x_fraction = 0.15;    ///< ROI extends this fraction of box width each side.
  double roi_up_fraction = 0.4;           ///< ROI starts this fraction of box height above the bottom.
  double roi_down_fraction = 0.3;         ///< ... and ends this fraction below it.
  /// Non-green pixels a robot row needs (of the box width not hidden by a
  /// nearer robot's box). High enough that a narrow field
  /// mark touching the sole from below is not taken for it.
  double min_row_fraction = 0.2;
  /// Parts starting this far (of box height) below the kept legs still count
  /// (the green gap at a standing robot's knee).
  double knee_gap_fraction = 0.06;
  /// ... if at least this fraction of the box height tall (a shin; a field
  /// line just below the soles is a thin band). 0: any height.
  double knee_part_min_height_fraction = 0.12;
  /// A part is linked across the knee gap only where it lies straight under
  /// kept pixels (in some column its topmost pixel has a kept pixel at most
  /// the gap above it: a shin under its thigh); false: where its top is
  /// within the gap below a kept part's bottom and their bounding boxes
  /// overlap horizontally (clutter beside the feet and under the box was
  /// linked that way).
  bool knee_link_below = true;
  /// u of the lowest row followed (as the true foot pixel: the mean column of
  /// the lowest robot row) instead of the opened row's.
  bool u_from_lowest_row = true;
  /// Raw pixels that go on this fraction of the box height below the last
  /// followed row (morph_kernel_px rows below the opened row) are a field
  /// mark touching the sole, not the sole: the foot stays at the opened row,
  /// u at the centre of its span. 0: off.
  double mark_tail_fraction = 0.03;
  /// In the rows followed below the robot row, a run of raw non-green pixels
  /// that reaches more than this fraction of the box width beyond the row
  /// above's span (either side) is a field line under the sole, not the
  /// sole's tip (which narrows downwards): it is skipped. < 0: off.
  double follow_overhang_fraction = 0.05;
  /// In the robot-row scan, a run of kept pixels that reaches the ROI's side
  /// border (where the image does not clip the ROI) is a field line crossing
  /// under the feet and joined to a sole: its pixels count neither for the
  /// row nor for u.
  bool border_run_is_line = true;
  double line_margin_fraction = 0.6;      ///< A row whose side margins are this non-green is a field line.
  double min_roi_green_fraction = 0.15;   ///< Less green in the ROI: unreliable, box bottom.
  /// Another robot's box hides this robot's pixels inside it only if its
  /// bottom is lower by more than this fraction of this box's height (it
  /// stands nearer); closer bottoms are two robots side by side, whose box
  /// bottoms are too noisy to say which is in front. Was 2 px.
  double nearer_margin_fraction = 0.1;
  /// A foot row found more than this fraction of the box height above the
  /// box bottom is not trusted (what is left of a robot whose feet a nearer
  /// one hides, once its box is masked: an arm, a cut-off leg): box bottom,
  /// kBoxBottom. >= 1: off.
  double max_rise_fraction = 0.2;
  // The lowest row by excess green (lowest_row.hpp): in the rows around the
  // row the mask found, a pixel is sole where its excess green (2G - R - B)
  // is far enough from the grass just below it towards the sole above; the
  // lowest such row and its mean column are the foot. The mask alone takes
  // shadowed grass under a sole for robot and a sole's blurred last row for
  // green. false: the mask's row and u.
  bool exg_lowest_row = true;
  double exg_sole_fraction = 0.65;  ///< Of the way from grass to sole level, [0, 1].
  int exg_rows_up = 2;              ///< Rows above the mask's row looked at.
  int exg_rows_down = 1;            ///< Rows below it looked at.
  int exg_grass_below_rows = 3;     ///< Grass level of a row from the 2 rows this far below.
  double exg_line_margin = 10.0;    ///< Brighter (max of B, G, R) than that grass by this: a line, [0, 255].
  // The lowest row by the soles (sole.hpp), tried first: in the box's
  // columns, from max_rise_fraction of the box height above its bottom down
  // to the ROI's end, the lowest rows of sole pixels (grey: chroma under
  // sole_chroma_fraction of the ROI grass's; dark: max(B, G, R) under
  // sole_dark_fraction of the grass's), sole_thick_fraction of the box
  // height tall, each with sole_min_row_fraction of the box width. Field
  // lines and the body are bright, shadowed or worn grass keeps its
  // chroma. None found: the mask scan below. false (shipped): the mask scan
  // only; on, low-saturation textured carpets in warm dim light are read as
  // soles (docs/heading_foot_geometry.md, "Foot: the sole rule").
  bool sole_lowest_row = false;
  double sole_chroma_fraction = 0.5;   ///< [0, 1].
  double sole_dark_fraction = 0.6;     ///< [0, 2].
  double sole_min_row_fraction = 0.03; ///< Of the box width, [0, 1].
  double sole_thick_fraction = 0.02;   ///< Of the box height, [0, 0.5].
};

/// Keys: the member names above, range-checked. Calls m.finish().
FootConfig parse_foot_config(const config::Map& m);
/// The `foot:` section's keys.
const config::Section<FootConfig>& foot_config_schema();

enum class FieldColourState : std::uint8_t {
  kStatic,      ///< auto_green off: config thresholds in use.
  kUnknown,     ///< No frame seen yet (config thresholds in use).
  kReliable,    ///< Automatic estimate in use.
  kUnreliable,  ///< Too little green in the last frame: feet fall back to box bottoms.
};

/// Current field-green thresholds. Plain data.
struct FieldColour {
  FieldColourState state = FieldColourState::kUnknown;
  double hue_centre = 60.0;    ///< OpenCV hue units.
  double sat_min = 50.0;
  double green_fraction = 0.0; ///< Of the last sampled region.
};

class FootDetector {
 public:
  explicit FootDetector(const FootConfig& config = {});

  /// Once per frame, before refine(): updates the automatic field-green
  /// estimate from the frame (8-bit BGR). Returns the new state.
  FieldColourState observe_frame(const cv::Mat& bgr);
  [[nodiscard]] const FieldColour& field() const { return field_; }
  [[nodiscard]] const FootConfig& config() const { return cfg_; }

  /// Fills obs.foot_px and obs.foot_status from obs.box. Never throws; boxes
  /// partly or wholly outside the image are handled (box bottom, flagged).
  FootStatus refine(const cv::Mat& bgr, Observation& obs) const;
  /// Same, knowing the frame's other detector boxes: pixels inside a box
  /// whose bottom is lower in the image (a nearer robot, drawn in front) are
  /// not taken for this robot's feet. `others` may contain obs.box itself.
  FootStatus refine(const cv::Mat& bgr, Observation& obs,
                    const std::vector<cv::Rect2f>& others) const;

  /// The green mask (255 = field green) of `bgr` with the current thresholds.
  void green_mask(const cv::Mat& bgr, cv::Mat& mask) const;

 private:
  FootConfig cfg_;
  FieldColour field_;
  cv::Mat kernel_;
  std::vector<int> hue_sat_hist_;  ///< observe_frame()'s scratch: 180 x 256 counts.
};

}  // namespace twinsight::foot
