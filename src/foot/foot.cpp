#include "twinsight/foot/foot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "twinsight/foot/lowest_row.hpp"
#include "twinsight/foot/sole.hpp"

namespace twinsight::foot {
namespace {

cv::Point2f box_bottom(const cv::Rect2f& box) {
  return {box.x + 0.5F * box.width, box.y + box.height};
}

// The non-zero pixels of row `r` of `mask` within columns [lo - 1, hi + 1]:
// their count, column sum and span. Used to follow a sole (and a mark under
// it) downwards one row at a time. With overhang >= 0, runs of non-zero
// pixels that go on more than `overhang` columns beyond that window (either
// side) are left out: a field line under the sole, not its tip.
struct RowSpan {
  int count = 0;
  double sum_u = 0.0;
  int lo = 0, hi = -1;  ///< hi < lo: none.
};
RowSpan row_span(const cv::Mat& mask, int r, int lo, int hi, int overhang = -1) {
  RowSpan s;
  s.lo = mask.cols;
  const auto* q = mask.ptr<std::uint8_t>(r);
  const int a = std::max(0, lo - 1), b = std::min(mask.cols - 1, hi + 1);
  for (int c = a; c <= b; ++c) {
    if (q[c] == 0) continue;
    // One run of non-zero pixels, [start, end]; its part inside [a, b] counts.
    int start = c, end = c;
    while (start > 0 && q[start - 1] != 0) --start;
    while (end + 1 < mask.cols && q[end + 1] != 0) ++end;
    const int in_end = std::min(end, b);
    if (overhang < 0 || (start >= a - overhang && end <= b + overhang)) {
      const int n = in_end - c + 1;
      s.count += n;
      s.sum_u += 0.5 * (c + in_end) * n;
      s.lo = std::min(s.lo, c);
      s.hi = std::max(s.hi, in_end);
    }
    c = end;
  }
  return s;
}

// Whether component `l` (bounding box x, top, w, h) lies straight under a
// kept pixel with at most `gap` rows between them: in some column, its
// topmost pixel has a kept pixel at most `gap` rows above it.
bool under_kept(const cv::Mat& labels, const std::vector<std::uint8_t>& keep, int l, int x, int top,
                int w, int h, int gap) {
  for (int c = x; c < x + w; ++c) {
    int first = -1;
    for (int r = top; r < top + h && first < 0; ++r) {
      if (labels.at<int>(r, c) == l) first = r;
    }
    for (int r = first - 1; first > 0 && r >= std::max(0, first - 1 - gap); --r) {
      if (keep[static_cast<std::size_t>(labels.at<int>(r, c))] != 0) return true;
    }
  }
  return false;
}

}  // namespace

namespace {

/// Field green: the static window, the automatic estimate, the mask.
void add_green_keys(config::Section<FootConfig>& s) {
  using F = FootConfig;
  s.number("hue_min", &F::hue_min, 0, 179, "OpenCV hue", "static field green")
      .number("hue_max", &F::hue_max, 0, 179, "OpenCV hue", ">= hue_min")
      .number("sat_min", &F::sat_min, 0, 255, "", "saturation floor")
      .number("val_min", &F::val_min, 0, 255, "", "value floor (low, shadows stay green)")
      .number("val_max", &F::val_max, 0, 255, "", ">= val_min")
      .flag("auto_green", &F::auto_green, "estimate the field green from each frame")
      .number("auto_hue_halfwidth", &F::auto_hue_halfwidth, 1, 60, "OpenCV hue",
              "green = estimated hue +- this")
      .number("auto_update_rate", &F::auto_update_rate, 0.0, 1.0, "",
              "weight of each new frame in the estimate")
      .number("auto_sat_fraction", &F::auto_sat_fraction, 0.0, 1.0, "",
              "green's saturation floor, fraction of the field's median S")
      .number("auto_region_fraction", &F::auto_region_fraction, 0.05, 1.0, "",
              "lower part of the image that is sampled")
      .number("min_field_fraction", &F::min_field_fraction, 0.0, 1.0, "",
              "sampled pixels that must be green to trust the estimate")
      .number("morph_kernel_px", &F::morph_kernel_px, 0, 31, "px",
              "erode-then-dilate kernel (0 = none)")
      .number("roi_margin_x_fraction", &F::roi_margin_x_fraction, 0.0, 2.0, "of box width",
              "the ROI extends this far each side")
      .number("roi_up_fraction", &F::roi_up_fraction, 0.0, 1.0, "of box height",
              "the ROI starts this far above the box bottom")
      .number("roi_down_fraction", &F::roi_down_fraction, 0.0, 2.0, "of box height",
              "... and ends this far below it")
      .number("min_roi_green_fraction", &F::min_roi_green_fraction, 0.0, 1.0, "",
              "less green around a box: unreliable, fall back to the box bottom")
      .number("line_margin_fraction", &F::line_margin_fraction, 0.0, 1.0, "",
              "a row whose side margins are this non-green is a field line");
}

/// The foot scan: robot rows, knee gap, field marks and lines, nearer robots.
void add_scan_keys(config::Section<FootConfig>& s) {
  using F = FootConfig;
  s.number("min_row_fraction", &F::min_row_fraction, 0.0, 1.0, "of box width",
           "robot pixels the foot row needs")
      .number("knee_gap_fraction", &F::knee_gap_fraction, 0.0, 0.5, "of box height",
              "parts this far below the legs still count (knee gap)")
      .number("knee_part_min_height_fraction", &F::knee_part_min_height_fraction, 0.0, 1.0,
              "of box height", "... if this tall (a shin, not a field line)")
      .flag("knee_link_below", &F::knee_link_below,
            "... and straight under the kept legs (false: bounding boxes overlapping)")
      .flag("u_from_lowest_row", &F::u_from_lowest_row,
            "foot u = mean column of the lowest robot row reached")
      .number("mark_tail_fraction", &F::mark_tail_fraction, 0.0, 0.5, "of box height",
              "non-green going on this far below the sole = a field mark")
      .number("follow_overhang_fraction", &F::follow_overhang_fraction, -1.0, 1.0,
              "of box width",
              "a run below the sole reaching this far past it = a field line (< 0 = off)")
      .flag("border_run_is_line", &F::border_run_is_line,
            "a run of the foot rows reaching the ROI's side border = a field line")
      .number("nearer_margin_fraction", &F::nearer_margin_fraction, 0.0, 1.0, "of box height",
              "another box hides this robot's pixels if its bottom is this much lower")
      .number("max_rise_fraction", &F::max_rise_fraction, 0.0, 1.0, "of box height",
              "a foot row this far above the box bottom is no foot: box bottom");
}

/// The lowest row by excess green and by the soles.
void add_lowest_row_keys(config::Section<FootConfig>& s) {
  using F = FootConfig;
  s.flag("exg_lowest_row", &F::exg_lowest_row,
         "lowest row and u by excess green (2G-R-B) around the mask's row: shadowed grass is "
         "not sole, a blurred last sole row is")
      .number("exg_sole_fraction", &F::exg_sole_fraction, 0.0, 1.0, "",
              "... a sole pixel is this far from the grass level (just below) to the sole level")
      .number("exg_rows_up", &F::exg_rows_up, 0, 20, "rows", "... rows above the mask's row looked at")
      .number("exg_rows_down", &F::exg_rows_down, 0, 20, "rows", "... rows below it")
      .number("exg_grass_below_rows", &F::exg_grass_below_rows, 1, 20, "rows",
              "... grass level of a row from the 2 rows this far below")
      .number("exg_line_margin", &F::exg_line_margin, 0.0, 255.0, "",
              "... brighter (max of B,G,R) than that grass by this: a field line (the soles "
              "are dark)")
      .flag("sole_lowest_row", &F::sole_lowest_row,
            "foot = lowest rows of sole pixels (grey and darker than the ROI's grass) in the "
            "box's columns, tried before the mask scan")
      .number("sole_chroma_fraction", &F::sole_chroma_fraction, 0.0, 1.0, "",
              "... sole chroma (2G-R-B)/(B+G+R+1) below this fraction of the grass's")
      .number("sole_dark_fraction", &F::sole_dark_fraction, 0.0, 2.0, "",
              "... sole max(B,G,R) below this fraction of the grass's")
      .number("sole_min_row_fraction", &F::sole_min_row_fraction, 0.0, 1.0, "of box width",
              "... sole pixels a row needs")
      .number("sole_thick_fraction", &F::sole_thick_fraction, 0.0, 0.5, "of box height",
              "... rows the soles are tall at least");
}

}  // namespace

const config::Section<FootConfig>& foot_config_schema() {
  static const auto s = [] {
    config::Section<FootConfig> s;
    add_green_keys(s);
    add_scan_keys(s);
    add_lowest_row_keys(s);
    s.check([](const config::Map& m, FootConfig& c) {
      if (c.hue_min > c.hue_max) m.fail("hue_max", "a value >= hue_min");
      if (c.val_min > c.val_max) m.fail("val_max", "a value >= val_min");
    });
    return s;
  }();
  return s;
}

FootConfig parse_foot_config(const config::Map& m) { return foot_config_schema().parse(m); }

FootDetector::FootDetector(const FootConfig& config) : cfg_(config) {
  field_.state = cfg_.auto_green ? FieldColourState::kUnknown : FieldColourState::kStatic;
  field_.hue_centre = 0.5 * (cfg_.hue_min + cfg_.hue_max);
  field_.sat_min = cfg_.sat_min;
  if (cfg_.morph_kernel_px > 0) {
    kernel_ = cv::getStructuringElement(cv::MORPH_RECT,
                                        cv::Size(cfg_.morph_kernel_px, cfg_.morph_kernel_px));
  }
}

namespace {

constexpr int kHues = 180, kSats = 256;  // OpenCV's 8-bit HSV ranges
using HueCounts = std::array<int, kHues>;

// The bottom `fraction` of the frame at quarter size, in HSV.
cv::Mat field_region_hsv(const cv::Mat& bgr, double fraction) {
  const int y0 = static_cast<int>(bgr.rows * (1.0 - fraction));
  const cv::Mat region = bgr.rowRange(std::clamp(y0, 0, bgr.rows - 1), bgr.rows);
  cv::Mat small, hsv;
  cv::resize(region, small, cv::Size(std::max(1, region.cols / 4), std::max(1, region.rows / 4)),
             0, 0, cv::INTER_NEAREST);
  cv::cvtColor(small, hsv, cv::COLOR_BGR2HSV);
  return hsv;
}

// One pass: a hue x saturation histogram (`hist`, kHues x kSats) of the pixels above the
// saturation floor and inside the value window, and its sum over saturation per hue.
HueCounts fill_hue_sat_hist(const cv::Mat& hsv, const FootConfig& cfg, std::vector<int>& hist) {
  hist.assign(static_cast<std::size_t>(kHues) * kSats, 0);
  HueCounts hue_count{};
  for (int r = 0; r < hsv.rows; ++r) {
    const auto* p = hsv.ptr<cv::Vec3b>(r);
    for (int c = 0; c < hsv.cols; ++c) {
      if (p[c][1] >= cfg.sat_min && p[c][2] >= cfg.val_min && p[c][2] <= cfg.val_max &&
          p[c][0] < kHues) {
        ++hist[static_cast<std::size_t>(p[c][0]) * kSats + static_cast<std::size_t>(p[c][1])];
        ++hue_count[p[c][0]];
      }
    }
  }
  return hue_count;
}

// The peak hue inside [hue_min, hue_max] of the counts summed over the green window width
// (-1 when the range is empty), its sum in `best_count`.
int green_peak(const HueCounts& hue_count, const FootConfig& cfg, int& best_count) {
  const int hw = cfg.auto_hue_halfwidth;
  int best = -1;
  best_count = -1;
  for (int h = cfg.hue_min; h <= cfg.hue_max; ++h) {
    int sum = 0;
    for (int d = -hw; d <= hw; ++d) {
      const int k = h + d;
      if (k >= cfg.hue_min && k <= cfg.hue_max) sum += hue_count[static_cast<std::size_t>(k)];
    }
    if (sum > best_count) {
      best_count = sum;
      best = h;
    }
  }
  return best;
}

// Mean hue and median saturation of the pixels within the window half width of the peak
// `best` (any hue, not only those inside [hue_min, hue_max]); false when there are none.
bool peak_hue_and_saturation(const std::vector<int>& hist, const HueCounts& hue_count, int best,
                             const FootConfig& cfg, double& hue, int& median_sat) {
  const int hw = cfg.auto_hue_halfwidth;
  double sum_h = 0.0;
  long count = 0;
  std::array<long, kSats> sat_count{};
  for (int h = std::max(0, best - hw); h <= std::min(kHues - 1, best + hw); ++h) {
    sum_h += static_cast<double>(h) * hue_count[static_cast<std::size_t>(h)];
    count += hue_count[static_cast<std::size_t>(h)];
    for (int sv = cfg.sat_min; sv < kSats; ++sv) {
      sat_count[static_cast<std::size_t>(sv)] +=
          hist[static_cast<std::size_t>(h) * kSats + static_cast<std::size_t>(sv)];
    }
  }
  if (count == 0) return false;
  hue = sum_h / static_cast<double>(count);
  // The (count / 2)-th smallest saturation (0-based), as nth_element gives.
  median_sat = cfg.sat_min;
  for (long seen = 0; median_sat < kSats; ++median_sat) {
    seen += sat_count[static_cast<std::size_t>(median_sat)];
    if (seen > count / 2) break;
  }
  return true;
}

}  // namespace

FieldColourState FootDetector::observe_frame(const cv::Mat& bgr) {
  if (!cfg_.auto_green) return field_.state;
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    field_.state = FieldColourState::kUnreliable;
    return field_.state;
  }
  const cv::Mat hsv = field_region_hsv(bgr, cfg_.auto_region_fraction);
  const int total = hsv.rows * hsv.cols;
  const HueCounts hue_count = fill_hue_sat_hist(hsv, cfg_, hue_sat_hist_);
  int best_count = -1;
  const int best = green_peak(hue_count, cfg_, best_count);
  field_.green_fraction = total > 0 ? static_cast<double>(best_count) / total : 0.0;
  double hue = 0.0;
  int median_sat = 0;
  if (field_.green_fraction < cfg_.min_field_fraction || best < 0 ||
      !peak_hue_and_saturation(hue_sat_hist_, hue_count, best, cfg_, hue, median_sat)) {
    field_.state = FieldColourState::kUnreliable;
    return field_.state;
  }
  const double sat = std::max<double>(cfg_.sat_min, cfg_.auto_sat_fraction * median_sat);
  if (field_.state == FieldColourState::kReliable || field_.state == FieldColourState::kUnreliable) {
    const double a = cfg_.auto_update_rate;
    field_.hue_centre += a * (hue - field_.hue_centre);
    field_.sat_min += a * (sat - field_.sat_min);
  } else {
    field_.hue_centre = hue;
    field_.sat_min = sat;
  }
  field_.state = FieldColourState::kReliable;
  return field_.state;
}

void FootDetector::green_mask(const cv::Mat& bgr, cv::Mat& mask) const {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  double h_lo = cfg_.hue_min, h_hi = cfg_.hue_max, s_lo = cfg_.sat_min;
  if (field_.state == FieldColourState::kReliable || field_.state == FieldColourState::kUnreliable) {
    h_lo = std::max<double>(cfg_.hue_min, field_.hue_centre - cfg_.auto_hue_halfwidth);
    h_hi = std::min<double>(cfg_.hue_max, field_.hue_centre + cfg_.auto_hue_halfwidth);
    s_lo = field_.sat_min;
  }
  cv::inRange(hsv, cv::Scalar(std::floor(h_lo), std::ceil(s_lo), cfg_.val_min),
              cv::Scalar(std::ceil(h_hi), 255, cfg_.val_max), mask);
}

FootStatus FootDetector::refine(const cv::Mat& bgr, Observation& obs) const {
  static const std::vector<cv::Rect2f> kNone;
  return refine(bgr, obs, kNone);
}

namespace {

// The ROI around a box's bottom (before clipping to the image), pixels.
cv::Rect wanted_roi(const FootConfig& cfg, const cv::Rect2f& box) {
  const double mx = cfg.roi_margin_x_fraction * box.width;
  return {cv::Point(static_cast<int>(std::floor(box.x - mx)),
                    static_cast<int>(std::floor(box.y + box.height * (1.0 - cfg.roi_up_fraction)))),
          cv::Point(static_cast<int>(std::ceil(box.x + box.width + mx)),
                    static_cast<int>(std::ceil(box.y + box.height * (1.0 + cfg.roi_down_fraction))))};
}

// Pixels (1) of the ROI inside the boxes of nearer robots (bottom lower in
// the image than this box's by more than the margin), which stand in front
// of this one; empty when none. Those pixels are cleared in `robot` and `raw`.
cv::Mat hide_nearer(const FootConfig& cfg, const cv::Rect2f& box, const cv::Rect& roi,
                    const std::vector<cv::Rect2f>& others, cv::Mat& robot, cv::Mat& raw) {
  const float bottom = box.y + box.height;
  const auto near_margin = static_cast<float>(cfg.nearer_margin_fraction * box.height);
  cv::Mat hidden;
  for (const cv::Rect2f& o : others) {
    if (o == box || !(o.y + o.height > bottom + near_margin)) continue;
    const cv::Rect r = cv::Rect(cv::Point(static_cast<int>(std::floor(o.x)) - roi.x,
                                          static_cast<int>(std::floor(o.y)) - roi.y),
                                cv::Point(static_cast<int>(std::ceil(o.x + o.width)) - roi.x,
                                          static_cast<int>(std::ceil(o.y + o.height)) - roi.y)) &
                       cv::Rect(0, 0, roi.width, roi.height);
    if (r.area() > 0) {
      robot(r).setTo(0);
      if (hidden.empty()) hidden = cv::Mat::zeros(roi.size(), CV_8U);
      hidden(r).setTo(1);
      raw(r).setTo(0);
    }
  }
  return hidden;
}

// What the steps of refine() share: the ROI's images and the box's columns.
struct Scan {
  const FootConfig& cfg;
  const cv::Rect2f& box;
  cv::Rect roi;        ///< In the image.
  cv::Mat bgr;         ///< The ROI of the frame.
  cv::Mat green, raw;  ///< Green mask; its complement less nearer robots' pixels.
  cv::Mat robot;       ///< raw, opened.
  cv::Mat hidden;      ///< Nearer robots' pixels (1), or empty.
  int bx0 = 0, bx1 = 0;  ///< The box's columns [bx0, bx1) in the ROI.
};

// A foot found in ROI coordinates.
struct FootRow {
  bool found = false;
  int row = -1;
  double u = 0.0;
};

// The sole rule (sole.hpp): the lowest rows of sole pixels in the box's
// columns, from max_rise_fraction of the box height above its bottom down.
FootRow sole_foot(const Scan& s) {
  const int rise = static_cast<int>(std::ceil(s.cfg.max_rise_fraction * s.box.height));
  const int bottom = static_cast<int>(std::floor(s.box.y + s.box.height)) - s.roi.y;
  const int r0 = std::clamp(bottom - rise, 0, s.roi.height);
  SoleParams sp;
  sp.chroma_fraction = s.cfg.sole_chroma_fraction;
  sp.dark_fraction = s.cfg.sole_dark_fraction;
  sp.min_row_fraction = s.cfg.sole_min_row_fraction;
  sp.thick_fraction = s.cfg.sole_thick_fraction;
  const GrassLevel grass = grass_level(s.bgr, s.green, s.hidden, 2);
  const SoleRow sole = find_sole_row(s.bgr, s.hidden, cv::Rect(s.bx0, r0, s.bx1 - s.bx0, s.roi.height - r0),
                                     grass, s.box.height, sp);
  if (sole.status != SoleStatus::kFound) return {};
  return {true, sole.row, sole.u};
}

// Keep the robot: components of the opened non-green mask that reach the top
// of the ROI in the box's columns (the legs go on upwards; field lines, the
// ball or a neighbour's shadow below the feet do not), and, transitively,
// the parts linked to them across the knee gap. Returns keep[label].
std::vector<std::uint8_t> keep_robot_parts(const Scan& s, cv::Mat& labels) {
  cv::Mat stats, centroids;
  const int n = cv::connectedComponentsWithStats(s.robot, labels, stats, centroids, 8, CV_32S);
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(n), 0);
  const int top_rows = std::max(2, s.roi.height / 10);
  bool any = false;
  for (int l = 1; l < n; ++l) {
    const int x = stats.at<int>(l, cv::CC_STAT_LEFT), w = stats.at<int>(l, cv::CC_STAT_WIDTH);
    if (stats.at<int>(l, cv::CC_STAT_TOP) < top_rows && x < s.bx1 && x + w > s.bx0) {
      keep[static_cast<std::size_t>(l)] = 1;
      any = true;
    }
  }
  if (!any) std::fill(keep.begin() + 1, keep.end(), 1);
  // A standing robot's shins are cut off from its thighs by a thin green gap
  // at the knee: parts at most `gap` rows below kept ones are kept too.
  const int gap = std::max(2, static_cast<int>(std::lround(s.cfg.knee_gap_fraction * s.box.height)));
  const int min_part_rows =
      static_cast<int>(std::lround(s.cfg.knee_part_min_height_fraction * s.box.height));
  for (bool grew = any; grew;) {
    grew = false;
    for (int l = 1; l < n; ++l) {
      if (keep[static_cast<std::size_t>(l)] != 0) continue;
      const int x = stats.at<int>(l, cv::CC_STAT_LEFT), w = stats.at<int>(l, cv::CC_STAT_WIDTH);
      const int top = stats.at<int>(l, cv::CC_STAT_TOP), h = stats.at<int>(l, cv::CC_STAT_HEIGHT);
      // A shin (with its foot) is tall; a field line a little below the
      // soles is a thin band.
      if (!(x < s.bx1 && x + w > s.bx0) || h < min_part_rows) continue;
      bool link = false;
      if (s.cfg.knee_link_below) {
        // Straight under kept pixels somewhere: a shin under its thigh, not
        // clutter that only overlaps the legs' bounding box.
        link = under_kept(labels, keep, l, x, top, w, h, gap);
      } else {
        for (int k = 1; k < n && !link; ++k) {
          if (keep[static_cast<std::size_t>(k)] == 0) continue;
          const int kx = stats.at<int>(k, cv::CC_STAT_LEFT), kw = stats.at<int>(k, cv::CC_STAT_WIDTH);
          const int ktop = stats.at<int>(k, cv::CC_STAT_TOP);
          const int kbottom = ktop + stats.at<int>(k, cv::CC_STAT_HEIGHT);
          link = top >= ktop && top <= kbottom + gap && x < kx + kw && x + w > kx;
        }
      }
      if (link) {
        keep[static_cast<std::size_t>(l)] = 1;
        grew = true;
      }
    }
  }
  return keep;
}

// The opening eats the thin tip of a slanted sole: from the robot row `r`
// (kept columns [lo, hi]), the raw mask is followed up to morph_kernel_px rows
// further down. Updates row, u (u_from_lowest_row) and [lo, hi].
void follow_sole_tip(const Scan& s, int overhang, int& row, double& u, int& lo, int& hi) {
  const int r = row;
  for (int rr = r + 1; rr < s.roi.height && rr <= r + s.cfg.morph_kernel_px; ++rr) {
    const RowSpan span = row_span(s.raw, rr, lo, hi, overhang);
    if (span.count == 0) break;
    row = rr;
    if (s.cfg.u_from_lowest_row) u = span.sum_u / span.count;
    lo = span.lo;
    hi = span.hi;
  }
}

// Whether raw pixels go on mark_tail_fraction of the box height below the
// followed rows ending at `row` (columns [lo, hi]): a field mark touching the
// sole (a slanted sole's tip ends within a few rows).
bool mark_tail_below(const Scan& s, int overhang, int row, int lo, int hi) {
  const int extra =
      std::max(1, static_cast<int>(std::lround(s.cfg.mark_tail_fraction * s.box.height)));
  int rows = 0;
  for (int rr = row + 1; rr < s.roi.height && rows < extra; ++rr, ++rows) {
    const RowSpan span = row_span(s.raw, rr, lo, hi, overhang);
    if (span.count == 0) break;
    lo = span.lo;
    hi = span.hi;
  }
  return rows >= extra;
}

// The lowest row by excess green around `row` (lowest_row.hpp), or not found.
FootRow exg_foot(const Scan& s, int row, int lo, int hi) {
  LowestRowParams lp;
  lp.sole_fraction = s.cfg.exg_sole_fraction;
  lp.rows_up = s.cfg.exg_rows_up;
  lp.rows_down = s.cfg.exg_rows_down;
  lp.grass_below_rows = s.cfg.exg_grass_below_rows;
  lp.line_margin = s.cfg.exg_line_margin;
  const LowestRow low = find_lowest_row(s.bgr, s.raw, s.hidden, row, lo, hi, lp);
  if (low.status != LowestRowStatus::kFound) return {};
  return {true, low.row, low.u};
}

// The robot pixels a row needs: min_row_fraction of the box width that is
// not hidden by a nearer robot's box in that row.
int need_in_row(const Scan& s, int r) {
  int visible = s.bx1 - s.bx0;
  if (!s.hidden.empty()) {
    const auto* h = s.hidden.ptr<std::uint8_t>(r);
    for (int c = s.bx0; c < s.bx1; ++c) visible -= h[c];
  }
  return std::max(2, static_cast<int>(std::lround(s.cfg.min_row_fraction * visible)));
}

// The mask scan: rows from the ROI's bottom up, the first with enough kept
// robot pixels in the box's columns whose side margins are not a field line;
// then the sole's tip, a field mark under it, and the excess-green row.
FootRow mask_scan_foot(const Scan& s) {
  cv::Mat labels;
  const std::vector<std::uint8_t> keep = keep_robot_parts(s, labels);
  const int w = s.roi.width;
  const int margin_cols = w - (s.bx1 - s.bx0);
  // Sides of the ROI that the image does not clip: a kept run reaching such
  // a border is a field line (border_run_is_line).
  const cv::Rect want = wanted_roi(s.cfg, s.box);
  const bool left_open = s.cfg.border_run_is_line && s.roi.x == want.x;
  const bool right_open = s.cfg.border_run_is_line && s.roi.br().x == want.br().x;
  const int overhang = s.cfg.follow_overhang_fraction < 0.0
                           ? -1
                           : static_cast<int>(std::lround(s.cfg.follow_overhang_fraction * s.box.width));
  for (int r = s.roi.height - 1; r >= 0; --r) {
    const auto* m = s.robot.ptr<std::uint8_t>(r);
    const auto* lab = labels.ptr<int>(r);
    const auto kept = [&](int c) { return keep[static_cast<std::size_t>(lab[c])] != 0; };
    // Robot columns of this row are [line_lo, line_hi): the kept runs from
    // the open borders inwards are a line's.
    int line_lo = 0, line_hi = w;
    while (left_open && line_lo < w && kept(line_lo)) ++line_lo;
    while (right_open && line_hi > line_lo && kept(line_hi - 1)) --line_hi;
    const int c0 = std::max(s.bx0, line_lo), c1 = std::min(s.bx1, line_hi);
    int count = 0, lo = c1, hi = c0 - 1;
    double sum_u = 0.0;
    for (int c = c0; c < c1; ++c) {
      if (!kept(c)) continue;
      ++count;
      sum_u += c;
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
    if (count < need_in_row(s, r)) continue;
    if (margin_cols >= 4) {
      int margin = 0;
      for (int c = 0; c < s.bx0; ++c) margin += m[c] != 0 ? 1 : 0;
      for (int c = s.bx1; c < w; ++c) margin += m[c] != 0 ? 1 : 0;
      if (margin >= s.cfg.line_margin_fraction * margin_cols) continue;  // A field line.
    }
    FootRow foot{true, r, sum_u / count};
    const double opened_span_u = 0.5 * (lo + hi);
    const int opened_lo = lo, opened_hi = hi;
    follow_sole_tip(s, overhang, foot.row, foot.u, lo, hi);
    // A field mark touching the sole: the foot stays at the opened row, u at
    // the centre of its span (the mark is solid where it meets the sole while
    // the rest of the sole's lower edge is a sparse blend row).
    if (s.cfg.mark_tail_fraction > 0.0 && foot.row == r + s.cfg.morph_kernel_px &&
        mark_tail_below(s, overhang, foot.row, lo, hi)) {
      return {true, r, opened_span_u};
    }
    if (s.cfg.exg_lowest_row) {
      const FootRow low = exg_foot(s, foot.row, opened_lo, opened_hi);
      if (low.found) return low;
    }
    return foot;
  }
  return {};
}

}  // namespace

FootStatus FootDetector::refine(const cv::Mat& bgr, Observation& obs,
                                const std::vector<cv::Rect2f>& others) const {
  const cv::Rect2f& box = obs.box;
  obs.foot_px = box_bottom(box);
  obs.foot_status = FootStatus::kBoxBottom;
  if (bgr.empty() || bgr.type() != CV_8UC3 || !(box.width >= 2.0F) || !(box.height >= 2.0F) ||
      !std::isfinite(box.x) || !std::isfinite(box.y) ||
      field_.state == FieldColourState::kUnreliable) {
    return obs.foot_status;
  }
  Scan s{cfg_, box, wanted_roi(cfg_, box) & cv::Rect(0, 0, bgr.cols, bgr.rows), {}, {}, {}, {}, {}};
  if (s.roi.width < 3 || s.roi.height < 3) return obs.foot_status;
  s.bgr = bgr(s.roi);
  green_mask(s.bgr, s.green);
  if (cv::countNonZero(s.green) < cfg_.min_roi_green_fraction * s.roi.area()) return obs.foot_status;
  cv::bitwise_not(s.green, s.raw);
  if (!kernel_.empty()) {
    cv::morphologyEx(s.raw, s.robot, cv::MORPH_OPEN, kernel_);
  } else {
    s.robot = s.raw.clone();
  }
  s.hidden = hide_nearer(cfg_, box, s.roi, others, s.robot, s.raw);
  s.bx0 = std::clamp(static_cast<int>(std::floor(box.x)) - s.roi.x, 0, s.roi.width);
  s.bx1 = std::clamp(static_cast<int>(std::ceil(box.x + box.width)) - s.roi.x, 0, s.roi.width);
  if (s.bx1 - s.bx0 < 2) return obs.foot_status;

  FootRow foot = cfg_.sole_lowest_row ? sole_foot(s) : FootRow{};
  if (!foot.found) foot = mask_scan_foot(s);
  if (!foot.found) return obs.foot_status;
  const float bottom = box.y + box.height;
  if (bottom - static_cast<float>(s.roi.y + foot.row) > cfg_.max_rise_fraction * box.height) {
    return obs.foot_status;  // Box bottom: the row found is no foot.
  }
  obs.foot_px = cv::Point2f(static_cast<float>(s.roi.x + foot.u), static_cast<float>(s.roi.y + foot.row));
  obs.foot_status = FootStatus::kSegmented;
  return obs.foot_status;
}

}  // namespace twinsight::foot
