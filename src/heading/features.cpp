#include "twinsight/heading/features.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace twinsight::heading {
namespace {

constexpr int kCellPx = 4;  // Each colour cell is averaged over kCellPx x kCellPx resized pixels.

// Colour cells of the whole box (see features.hpp), appended to `out`.
void append_body_cells(const cv::Mat& bgr, const cv::Rect& roi, const FeatureLayout& l,
                       std::vector<float>& out) {
  cv::Mat patch, hsv, grey;
  cv::resize(bgr(roi), patch, cv::Size(l.body_cols * kCellPx, l.body_rows * kCellPx), 0, 0,
             cv::INTER_AREA);
  cv::cvtColor(patch, hsv, cv::COLOR_BGR2HSV);
  cv::cvtColor(patch, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  const double v_mean = cv::mean(hsv)[2];
  const double g_scale = 1.0 / (stddev[0] + 8.0);
  const double per_cell = 1.0 / (kCellPx * kCellPx);
  for (int cy = 0; cy < l.body_rows; ++cy) {
    for (int cx = 0; cx < l.body_cols; ++cx) {
      double g = 0.0;
      int accent = 0, dark = 0;
      for (int y = cy * kCellPx; y < (cy + 1) * kCellPx; ++y) {
        const auto* pg = grey.ptr<std::uint8_t>(y);
        const auto* ph = hsv.ptr<cv::Vec3b>(y);
        for (int x = cx * kCellPx; x < (cx + 1) * kCellPx; ++x) {
          g += pg[x];
          const cv::Vec3b& h = ph[x];
          // Saturated and not field green (OpenCV hue 30..90): the coloured parts.
          if (h[1] >= 80 && h[2] >= 60 && (h[0] < 30 || h[0] > 90)) ++accent;
          if (h[2] < 0.4 * v_mean) ++dark;
        }
      }
      out.push_back(static_cast<float>((g * per_cell - mean[0]) * g_scale));
      out.push_back(static_cast<float>(accent * per_cell));
      out.push_back(static_cast<float>(dark * per_cell));
    }
  }
}

}  // namespace

const char* layout_kind_name(LayoutKind kind) {
  return kind == LayoutKind::kBodyCells ? "body_cells" : "paper";
}

bool parse_layout_kind(const std::string& name, LayoutKind& kind) {
  if (name == "paper") {
    kind = LayoutKind::kPaper;
  } else if (name == "body_cells") {
    kind = LayoutKind::kBodyCells;
  } else {
    return false;
  }
  return true;
}

int FeatureLayout::hog_length() const {
  const int blocks = (window_px - block_px) / block_stride_px + 1;
  const int cells = (block_px / cell_px) * (block_px / cell_px);
  return blocks * blocks * cells * nbins;
}

void FeatureLayout::validate() const {
  const bool ok = window_px >= 8 && window_px <= 512 && cell_px >= 2 && block_px >= cell_px &&
                  block_px % cell_px == 0 && block_stride_px > 0 &&
                  block_stride_px % cell_px == 0 && block_px <= window_px &&
                  (window_px - block_px) % block_stride_px == 0 && nbins >= 2 &&
                  nbins <= 36 && crop_top_fraction > 0.0 && crop_top_fraction <= 1.0 &&
                  (kind != LayoutKind::kBodyCells ||
                   (body_cols >= 1 && body_cols <= 32 && body_rows >= 1 && body_rows <= 64));
  if (!ok) {
    throw std::invalid_argument(
        "heading feature layout invalid: window_px=" + std::to_string(window_px) +
        " cell_px=" + std::to_string(cell_px) + " block_px=" + std::to_string(block_px) +
        " block_stride_px=" + std::to_string(block_stride_px) +
        " nbins=" + std::to_string(nbins) + " crop_top_fraction=" +
        std::to_string(crop_top_fraction) + " kind=" + layout_kind_name(kind) +
        " body_cols=" + std::to_string(body_cols) + " body_rows=" + std::to_string(body_rows));
  }
}

FeatureExtractor::FeatureExtractor(const FeatureLayout& layout)
    : layout_(layout),
      hog_(cv::Size(layout.window_px, layout.window_px), cv::Size(layout.block_px, layout.block_px),
           cv::Size(layout.block_stride_px, layout.block_stride_px),
           cv::Size(layout.cell_px, layout.cell_px), layout.nbins) {
  layout_.validate();
}

CropStatus FeatureExtractor::extract(const cv::Mat& bgr, const cv::Rect2f& box,
                                     std::vector<float>& out, double* inside_fraction) const {
  if (inside_fraction != nullptr) *inside_fraction = 0.0;
  if (bgr.empty() || bgr.type() != CV_8UC3 || !(box.width > 0.0F) || !(box.height > 0.0F) ||
      !std::isfinite(box.x) || !std::isfinite(box.y)) {
    return CropStatus::kEmpty;
  }
  const cv::Rect2d crop(box.x, box.y, box.width, box.height * layout_.crop_top_fraction);
  const cv::Rect2d image(0, 0, bgr.cols, bgr.rows);
  const cv::Rect2d inside = crop & image;
  const cv::Rect roi(cv::Point(static_cast<int>(std::floor(inside.x)),
                               static_cast<int>(std::floor(inside.y))),
                     cv::Point(static_cast<int>(std::ceil(inside.x + inside.width)),
                               static_cast<int>(std::ceil(inside.y + inside.height))));
  const cv::Rect roi_in = roi & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (roi_in.width < 2 || roi_in.height < 2) return CropStatus::kEmpty;
  const double frac = inside.area() / crop.area();
  if (inside_fraction != nullptr) *inside_fraction = frac;

  const cv::Size win(layout_.window_px, layout_.window_px);
  cv::Mat patch;
  cv::resize(bgr(roi_in), patch, win, 0, 0, cv::INTER_AREA);
  cv::Mat grey, hsv;
  cv::cvtColor(patch, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(patch, hsv, cv::COLOR_BGR2HSV);
  cv::Mat hue;
  cv::extractChannel(hsv, hue, 0);

  std::vector<float> hog_grey, hog_hue;
  hog_.compute(grey, hog_grey);
  if (layout_.hog_channels() == 2) hog_.compute(hue, hog_hue);
  out.clear();
  out.reserve(static_cast<std::size_t>(layout_.feature_length()));
  out.insert(out.end(), hog_grey.begin(), hog_grey.end());
  out.insert(out.end(), hog_hue.begin(), hog_hue.end());
  if (layout_.kind == LayoutKind::kBodyCells) {
    const cv::Rect body = cv::Rect(cv::Point(static_cast<int>(std::floor(box.x)),
                                             static_cast<int>(std::floor(box.y))),
                                   cv::Point(static_cast<int>(std::ceil(box.x + box.width)),
                                             static_cast<int>(std::ceil(box.y + box.height)))) &
                          cv::Rect(0, 0, bgr.cols, bgr.rows);
    append_body_cells(bgr, body, layout_, out);
  }
  out.push_back(static_cast<float>((box.x + 0.5 * box.width) / bgr.cols));
  out.push_back(static_cast<float>((box.y + 0.5 * box.height) / bgr.rows));
  return frac < 0.999 ? CropStatus::kClipped : CropStatus::kOk;
}

FeatureScaling FeatureScaling::fit(const std::vector<std::vector<float>>& samples) {
  if (samples.empty()) throw std::invalid_argument("FeatureScaling::fit: no samples");
  FeatureScaling s;
  s.min = samples.front();
  s.max = samples.front();
  for (const auto& x : samples) {
    if (x.size() != s.min.size()) {
      throw std::invalid_argument("FeatureScaling::fit: samples of different lengths");
    }
    for (std::size_t i = 0; i < x.size(); ++i) {
      s.min[i] = std::min(s.min[i], x[i]);
      s.max[i] = std::max(s.max[i], x[i]);
    }
  }
  return s;
}

void FeatureScaling::apply(std::vector<float>& x) const {
  for (std::size_t i = 0; i < x.size() && i < min.size(); ++i) {
    const float range = max[i] - min[i];
    x[i] = range > 0.0F ? (x[i] - min[i]) / range : 0.0F;
  }
}

}  // namespace twinsight::heading
