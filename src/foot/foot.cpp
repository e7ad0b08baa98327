#include "twinsight/foot/foot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "twinsight/foot/lowest_row.hpp"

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

FootConfig parse_foot_config(const config::Map& m) {
  FootConfig c;
  m.read("hue_min", c.hue_min, 0, 179);
  m.read("hue_max", c.hue_max, 0, 179);
  m.read("sat_min", c.sat_min, 0, 255);
  m.read("val_min", c.val_min, 0, 255);
  m.read("val_max", c.val_max, 0, 255);
  m.read("auto_green", c.auto_green);
  m.read("auto_hue_halfwidth", c.auto_hue_halfwidth, 1, 60);
  m.read("auto_sat_fraction", c.auto_sat_fraction, 0.0, 1.0);
  m.read("auto_update_rate", c.auto_update_rate, 0.0, 1.0);
  m.read("auto_region_fraction", c.auto_region_fraction, 0.05, 1.0);
  m.read("min_field_fraction", c.min_field_fraction, 0.0, 1.0);
  m.read("morph_kernel_px", c.morph_kernel_px, 0, 31);
  m.read("roi_margin_x_fraction", c.roi_margin_x_fraction, 0.0, 2.0);
  m.read("roi_up_fraction", c.roi_up_fraction, 0.0, 1.0);
  m.read("roi_down_fraction", c.roi_down_fraction, 0.0, 2.0);
  m.read("min_row_fraction", c.min_row_fraction, 0.0, 1.0);
  m.read("knee_gap_fraction", c.knee_gap_fraction, 0.0, 0.5);
  m.read("knee_part_min_height_fraction", c.knee_part_min_height_fraction, 0.0, 1.0);
  m.read("knee_link_below", c.knee_link_below);
  m.read("u_from_lowest_row", c.u_from_lowest_row);
  m.read("mark_tail_fraction", c.mark_tail_fraction, 0.0, 0.5);
  m.read("follow_overhang_fraction", c.follow_overhang_fraction, -1.0, 1.0);
  m.read("border_run_is_line", c.border_run_is_line);
  m.read("nearer_margin_fraction", c.nearer_margin_fraction, 0.0, 1.0);
  m.read("max_rise_fraction", c.max_rise_fraction, 0.0, 1.0);
  m.read("exg_lowest_row", c.exg_lowest_row);
  m.read("exg_sole_fraction", c.exg_sole_fraction, 0.0, 1.0);
  m.read("exg_rows_up", c.exg_rows_up, 0, 20);
  m.read("exg_rows_down", c.exg_rows_down, 0, 20);
  m.read("exg_grass_below_rows", c.exg_grass_below_rows, 1, 20);
  m.read("exg_line_margin", c.exg_line_margin, 0.0, 255.0);
  m.read("line_margin_fraction", c.line_margin_fraction, 0.0, 1.0);
  m.read("min_roi_green_fraction", c.min_roi_green_fraction, 0.0, 1.0);
  if (c.hue_min > c.hue_max) m.fail("hue_max", "a value >= hue_min");
  if (c.val_min > c.val_max) m.fail("val_max", "a value >= val_min");
  m.finish();
  return c;
}

FootDetector::FootDetector(const FootConfig& config) : cfg_(config) {
  field_.state = cfg_.auto_green ? FieldColourState::kUnknown : FieldColourState::kStatic;
  field_.hue_centre = 0.5 * (cfg_.hue_min + cfg_.hue_max);
  field_.sat_min = cfg_.sat_min;
  if (cfg_.morph_kernel_px > 0) {
    kernel_ = cv::getStructuringElement(cv::MORPH_RECT,
                                        cv::Size(cfg_.morph_kernel_px, cfg_.morph_kernel_px));
  }
}

FieldColourState FootDetector::observe_frame(const cv::Mat& bgr) {
  if (!cfg_.auto_green) return field_.state;
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    field_.state = FieldColourState::kUnreliable;
    return field_.state;
  }
  const int y0 = static_cast<int>(bgr.rows * (1.0 - cfg_.auto_region_fraction));
  const cv::Mat region = bgr.rowRange(std::clamp(y0, 0, bgr.rows - 1), bgr.rows);
  cv::Mat small, hsv;
  cv::resize(region, small, cv::Size(std::max(1, region.cols / 4), std::max(1, region.rows / 4)),
             0, 0, cv::INTER_NEAREST);
  cv::cvtColor(small, hsv, cv::COLOR_BGR2HSV);
  // One pass: a hue x saturation histogram of the pixels above the
  // saturation floor and inside the value window. Everything below (the
  // green window, its mean hue, its median saturation) is read from it.
  constexpr int kHues = 180, kSats = 256;
  hue_sat_hist_.assign(static_cast<std::size_t>(kHues) * kSats, 0);
  const auto bin = [&](int h, int s) -> int& {
    return hue_sat_hist_[static_cast<std::size_t>(h) * kSats + static_cast<std::size_t>(s)];
  };
  const int total = hsv.rows * hsv.cols;
  std::array<int, kHues> hue_count{};  // The histogram summed over saturation.
  for (int r = 0; r < hsv.rows; ++r) {
    const auto* p = hsv.ptr<cv::Vec3b>(r);
    for (int c = 0; c < hsv.cols; ++c) {
      if (p[c][1] >= cfg_.sat_min && p[c][2] >= cfg_.val_min && p[c][2] <= cfg_.val_max &&
          p[c][0] < kHues) {
        ++bin(p[c][0], p[c][1]);
        ++hue_count[p[c][0]];
      }
    }
  }
  // Peak of the histogram (hues inside [hue_min, hue_max]) summed over the
  // green window width.
  const int hw = cfg_.auto_hue_halfwidth;
  int best = -1, best_count = -1;
  for (int h = cfg_.hue_min; h <= cfg_.hue_max; ++h) {
    int sum = 0;
    for (int d = -hw; d <= hw; ++d) {
      const int k = h + d;
      if (k >= cfg_.hue_min && k <= cfg_.hue_max) sum += hue_count[static_cast<std::size_t>(k)];
    }
    if (sum > best_count) {
      best_count = sum;
      best = h;
    }
  }
  field_.green_fraction = total > 0 ? static_cast<double>(best_count) / total : 0.0;
  if (field_.green_fraction < cfg_.min_field_fraction || best < 0) {
    field_.state = FieldColourState::kUnreliable;
    return field_.state;
  }
  // Mean hue and median saturation of the pixels within hw of the peak (any
  // hue, not only those inside [hue_min, hue_max]).
  double sum_h = 0.0;
  long count = 0;
  std::array<long, kSats> sat_count{};
  for (int h = std::max(0, best - hw); h <= std::min(kHues - 1, best + hw); ++h) {
    sum_h += static_cast<double>(h) * hue_count[static_cast<std::size_t>(h)];
    count += hue_count[static_cast<std::size_t>(h)];
    for (int sv = cfg_.sat_min; sv < kSats; ++sv) sat_count[static_cast<std::size_t>(sv)] += bin(h, sv);
  }
  if (count == 0) {
    field_.state = FieldColourState::kUnreliable;
    return field_.state;
  }
  const double hue = sum_h / static_cast<double>(count);
  // The (count / 2)-th smallest saturation (0-based), as nth_element gives.
  int median_sat = cfg_.sat_min;
  for (long seen = 0; median_sat < kSats; ++median_sat) {
    seen += sat_count[static_cast<std::size_t>(median_sat)];
    if (seen > count / 2) break;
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
  const double mx = cfg_.roi_margin_x_fraction * box.width;
  const cv::Rect want(cv::Point(static_cast<int>(std::floor(box.x - mx)),
                                static_cast<int>(std::floor(box.y + box.height * (1.0 - cfg_.roi_up_fraction)))),
                      cv::Point(static_cast<int>(std::ceil(box.x + box.width + mx)),
                                static_cast<int>(std::ceil(box.y + box.height * (1.0 + cfg_.roi_down_fraction)))));
  const cv::Rect roi = want & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (roi.width < 3 || roi.height < 3) return obs.foot_status;

  cv::Mat green;
  green_mask(bgr(roi), green);
  if (cv::countNonZero(green) < cfg_.min_roi_green_fraction * roi.area()) return obs.foot_status;
  cv::Mat raw, robot;
  cv::bitwise_not(green, raw);
  if (!kernel_.empty()) {
    cv::morphologyEx(raw, robot, cv::MORPH_OPEN, kernel_);
  } else {
    robot = raw;
  }
  // Nearer robots (box bottom lower in the image by the margin) in front of
  // this one.
  const float bottom = box.y + box.height;
  const auto near_margin = static_cast<float>(cfg_.nearer_margin_fraction * box.height);
  cv::Mat hidden;  // Pixels of nearer robots' boxes (1), lazily allocated.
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

  // Keep the robot: components of the non-green mask that reach the top of
  // the ROI (the legs go on upwards); field lines, the ball or a neighbour's
  // shadow below the feet do not.
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(robot, labels, stats, centroids, 8, CV_32S);
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(n), 0);
  const int bx0 = std::clamp(static_cast<int>(std::floor(box.x)) - roi.x, 0, roi.width);
  const int bx1 = std::clamp(static_cast<int>(std::ceil(box.x + box.width)) - roi.x, 0, roi.width);
  if (bx1 - bx0 < 2) return obs.foot_status;
  const int top_rows = std::max(2, roi.height / 10);
  bool any = false;
  for (int l = 1; l < n; ++l) {
    const int x = stats.at<int>(l, cv::CC_STAT_LEFT), w = stats.at<int>(l, cv::CC_STAT_WIDTH);
    if (stats.at<int>(l, cv::CC_STAT_TOP) < top_rows && x < bx1 && x + w > bx0) {
      keep[static_cast<std::size_t>(l)] = 1;
      any = true;
    }
  }
  if (!any) std::fill(keep.begin() + 1, keep.end(), 1);
  // A standing robot's shins are cut off from its thighs by a thin green gap
  // at the knee: also keep, transitively, components that start at most
  // `gap` rows below a kept one and overlap it horizontally. A field line or
  // the ball below the feet lies farther below (or is caught by the margin
  // test below).
  const int gap = std::max(2, static_cast<int>(std::lround(cfg_.knee_gap_fraction * box.height)));
  const int min_part_rows =
      static_cast<int>(std::lround(cfg_.knee_part_min_height_fraction * box.height));
  for (bool grew = any; grew;) {
    grew = false;
    for (int l = 1; l < n; ++l) {
      if (keep[static_cast<std::size_t>(l)] != 0) continue;
      const int x = stats.at<int>(l, cv::CC_STAT_LEFT), w = stats.at<int>(l, cv::CC_STAT_WIDTH);
      const int top = stats.at<int>(l, cv::CC_STAT_TOP);
      if (!(x < bx1 && x + w > bx0)) continue;
      // A shin (with its foot) is tall; a field line a little below the
      // soles is a thin band.
      if (stats.at<int>(l, cv::CC_STAT_HEIGHT) < min_part_rows) continue;
      if (cfg_.knee_link_below) {
        // The part must lie straight under kept pixels somewhere (at most
        // `gap` green rows between, same column): a shin under its thigh.
        // An object that only overlaps the legs' bounding box (clutter
        // beside and below the feet) does not.
        if (under_kept(labels, keep, l, x, top, w, stats.at<int>(l, cv::CC_STAT_HEIGHT), gap)) {
          keep[static_cast<std::size_t>(l)] = 1;
          grew = true;
        }
        continue;
      }
      for (int k = 1; k < n; ++k) {
        if (keep[static_cast<std::size_t>(k)] == 0) continue;
        const int kx = stats.at<int>(k, cv::CC_STAT_LEFT), kw = stats.at<int>(k, cv::CC_STAT_WIDTH);
        const int kbottom = stats.at<int>(k, cv::CC_STAT_TOP) + stats.at<int>(k, cv::CC_STAT_HEIGHT);
        if (top >= stats.at<int>(k, cv::CC_STAT_TOP) && top <= kbottom + gap && x < kx + kw &&
            x + w > kx) {
          keep[static_cast<std::size_t>(l)] = 1;
          grew = true;
          break;
        }
      }
    }
  }

  // The robot pixels a row needs: a fraction of the box width that is not
  // hidden by a nearer robot's box in that row.
  const auto need_in_row = [&](int r) {
    int visible = bx1 - bx0;
    if (!hidden.empty()) {
      const auto* h = hidden.ptr<std::uint8_t>(r);
      for (int c = bx0; c < bx1; ++c) visible -= h[c];
    }
    return std::max(2, static_cast<int>(std::lround(cfg_.min_row_fraction * visible)));
  };
  const int margin_cols = roi.width - (bx1 - bx0);
  // Sides of the ROI that the image does not clip: a kept run reaching such
  // a border is a field line (border_run_is_line).
  const bool left_open = cfg_.border_run_is_line && roi.x == want.x;
  const bool right_open = cfg_.border_run_is_line && roi.br().x == want.br().x;
  const int overhang =
      cfg_.follow_overhang_fraction < 0.0
          ? -1
          : static_cast<int>(std::lround(cfg_.follow_overhang_fraction * box.width));
  for (int r = roi.height - 1; r >= 0; --r) {
    const auto* m = robot.ptr<std::uint8_t>(r);
    const auto* lab = labels.ptr<int>(r);
    const auto kept = [&](int c) { return keep[static_cast<std::size_t>(lab[c])] != 0; };
    // Robot columns of this row are [line_lo, line_hi): the kept runs from
    // the open borders inwards are a line's.
    int line_lo = 0, line_hi = roi.width;
    if (left_open) {
      while (line_lo < roi.width && kept(line_lo)) ++line_lo;
    }
    if (right_open) {
      while (line_hi > line_lo && kept(line_hi - 1)) --line_hi;
    }
    const int c0 = std::max(bx0, line_lo), c1 = std::min(bx1, line_hi);
    int count = 0;
    double sum_u = 0.0;
    for (int c = c0; c < c1; ++c) {
      if (kept(c)) {
        ++count;
        sum_u += c;
      }
    }
    if (count < need_in_row(r)) continue;
    if (margin_cols >= 4) {
      int margin = 0;
      for (int c = 0; c < bx0; ++c) margin += m[c] != 0 ? 1 : 0;
      for (int c = bx1; c < roi.width; ++c) margin += m[c] != 0 ? 1 : 0;
      if (margin >= cfg_.line_margin_fraction * margin_cols) continue;  // A field line.
    }
    // The opening eats the thin tip of a slanted sole: follow the raw mask a
    // few rows further down below the columns of the row found.
    int lo = c1, hi = c0 - 1;
    for (int c = c0; c < c1; ++c) {
      if (kept(c)) {
        lo = std::min(lo, c);
        hi = std::max(hi, c);
      }
    }
    int best_r = r;
    double best_u = sum_u / count;
    const double opened_span_u = 0.5 * (lo + hi);
    const int opened_lo = lo, opened_hi = hi;
    for (int rr = r + 1; rr < roi.height && rr <= r + cfg_.morph_kernel_px; ++rr) {
      const RowSpan span = row_span(raw, rr, lo, hi, overhang);
      if (span.count == 0) break;
      best_r = rr;
      // With u_from_lowest_row, u is that of the lowest row reached (as the
      // true foot pixel: the mean column of the lowest robot row); else it
      // stays that of the opened row.
      if (cfg_.u_from_lowest_row) best_u = span.sum_u / span.count;
      lo = span.lo;
      hi = span.hi;
    }
    // A sole ends within the followed rows or a little below (a slanted
    // sole's tip); raw pixels that go on `mark_tail_fraction` of the box
    // height below them are a field mark touching the sole (a white line under
    // the foot): the foot stays at the opened row.
    bool mark = false;
    if (cfg_.mark_tail_fraction > 0.0 && best_r == r + cfg_.morph_kernel_px) {
      // Follow the tail on down; a sole's slanted tip ends within a few more
      // rows, a field mark goes on.
      const int extra = std::max(1, static_cast<int>(std::lround(cfg_.mark_tail_fraction * box.height)));
      int tlo = lo, thi = hi, rows = 0;
      for (int rr = best_r + 1; rr < roi.height && rows < extra; ++rr, ++rows) {
        const RowSpan span = row_span(raw, rr, tlo, thi, overhang);
        if (span.count == 0) break;
        tlo = span.lo;
        thi = span.hi;
      }
      if (rows >= extra) {
        // The mark is solid where it meets the sole while the rest of the
        // sole's lower edge is a sparse blend row: the span's centre, not the
        // pixel mean.
        best_r = r;
        best_u = opened_span_u;
        mark = true;
      }
    }
    // Which pixels of the lowest rows are sole: by excess green rather than
    // by the HSV mask (lowest_row.hpp). Not where a field mark was found.
    if (cfg_.exg_lowest_row && !mark) {
      LowestRowParams lp;
      lp.sole_fraction = cfg_.exg_sole_fraction;
      lp.rows_up = cfg_.exg_rows_up;
      lp.rows_down = cfg_.exg_rows_down;
      lp.grass_below_rows = cfg_.exg_grass_below_rows;
      lp.line_margin = cfg_.exg_line_margin;
      const LowestRow low = find_lowest_row(bgr(roi), raw, hidden, best_r, opened_lo, opened_hi, lp);
      if (low.status == LowestRowStatus::kFound) {
        best_r = low.row;
        best_u = low.u;
      }
    }
    if (bottom - static_cast<float>(roi.y + best_r) > cfg_.max_rise_fraction * box.height) {
      return obs.foot_status;  // Box bottom: the row found is no foot.
    }
    obs.foot_px = cv::Point2f(static_cast<float>(roi.x + best_u), static_cast<float>(roi.y + best_r));
    obs.foot_status = FootStatus::kSegmented;
    return obs.foot_status;
  }
  return obs.foot_status;
}

}  // namespace twinsight::foot
