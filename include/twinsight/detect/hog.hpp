// Integral histograms of oriented gradients (Zhu et al., CVPR 2006) and the
// block pool the cascade draws its features from.
//
// Gradients: central differences on the grey image (replicated border),
// unsigned orientation in [0, 180) deg split into 9 bins of 20 deg, hard
// assignment, magnitude = round(hypot(gx, gy)) (integer, <= 361). One
// integral image per bin plus one of the total magnitude (10 channels,
// interleaved, uint32 with wrap-around arithmetic: any rectangle sum < 2^32 is
// exact), so any rectangle's histogram costs O(1).
//
// Block feature: a block is split into 2 x 2 cells; its 36-D feature is
// v[c * 9 + b] = sqrt(cell_c_bin_b / (block_total + kHogEps)) (L1-sqrt).
// Cell order: (0,0) (1,0) (0,1) (1,1) = top-left, top-right, bottom-left,
// bottom-right. Pure; thread-compatible.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace twinsight::detect {

constexpr int kHogBins = 9;
constexpr int kHogChannels = kHogBins + 1;  ///< 9 bins + total magnitude.
constexpr int kBlockDims = 4 * kHogBins;    ///< 36.
constexpr float kHogEps = 1.0F;             ///< Added to block totals (magnitude units).

/// Orientation bin (0..8) and magnitude of gradient (gx, gy), each in [-255, 255].
void gradient_bin(int gx, int gy, int& bin, int& magnitude);

/// Integral HOG of one 8-bit grey image.
class IntegralHog {
 public:
  /// Computes the 10 integral images of `grey` (CV_8UC1, may be empty).
  void compute(const cv::Mat& grey);

  [[nodiscard]] int width() const { return width_; }    ///< Image width, px.
  [[nodiscard]] int height() const { return height_; }  ///< Image height, px.
  /// uint32 per row of the integral table ((width + 1) * kHogChannels).
  [[nodiscard]] int row_stride() const { return (width_ + 1) * kHogChannels; }
  /// Entry (x, y, channel 0) of the table, x in [0, width], y in [0, height].
  [[nodiscard]] const std::uint32_t* at(int x, int y) const {
    return data_.data() + static_cast<std::size_t>(y) * row_stride() + x * kHogChannels;
  }
  /// Sum of `channel` over [x, x + w) x [y, y + h); the rectangle must lie inside.
  [[nodiscard]] std::uint32_t rect_sum(int x, int y, int w, int h, int channel) const;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint32_t> data_;
};

/// A block in window coordinates (pixels of the base window); w and h even.
struct Block {
  int x = 0, y = 0, w = 0, h = 0;
  bool operator==(const Block&) const = default;
};

/// The pool: sizes 8..win, aspect 1:1, 1:2, 2:1, positions on a grid of
/// max(4, size/4) px, all inside the window.
std::vector<Block> make_block_pool(int window_w_px, int window_h_px);

/// A block placed at a window scale: corner offsets (in uint32 entries) of its
/// 3 x 3 cell-corner grid relative to the window origin entry.
struct ScaledBlock {
  std::array<std::ptrdiff_t, 9> corner{};  ///< Row-major (y0,x0) (y0,x1) (y0,x2) (y1,x0) ...
};

/// Places `b` at window scale `scale` (>= 1) in a table with `row_stride`.
ScaledBlock scale_block(const Block& b, double scale, int row_stride);
/// Extent in pixels of `b` at `scale` (same rounding as scale_block).
cv::Rect scaled_block_rect(const Block& b, double scale);

/// The 36-D L1-sqrt feature of a placed block; `origin` = IntegralHog::at(x0, y0).
void block_feature(const std::uint32_t* origin, const ScaledBlock& sb, float* out36);

/// Cell-bin sum and block total of component `comp` (0..35) of a placed block.
inline void block_component(const std::uint32_t* origin, const ScaledBlock& sb, int comp,
                            std::uint32_t& cell_sum, std::uint32_t& total) {
  const int cell = comp / kHogBins;
  const int bin = comp % kHogBins;
  const int cx = cell & 1;
  const int cy = cell >> 1;
  const auto& c = sb.corner;
  const std::uint32_t* p00 = origin + c[cy * 3 + cx];
  const std::uint32_t* p01 = origin + c[cy * 3 + cx + 1];
  const std::uint32_t* p10 = origin + c[(cy + 1) * 3 + cx];
  const std::uint32_t* p11 = origin + c[(cy + 1) * 3 + cx + 1];
  cell_sum = p11[bin] - p10[bin] - p01[bin] + p00[bin];
  total = origin[c[8] + kHogBins] - origin[c[6] + kHogBins] - origin[c[2] + kHogBins] +
          origin[c[0] + kHogBins];
}

}  // namespace twinsight::detect
