#include "twinsight/detect/hog.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace twinsight::detect {

namespace {

constexpr int kGradRange = 511;  // gx, gy in [-255, 255]

// LUT entry: bin in the top 4 bits, magnitude in the low 12.
const std::vector<std::uint16_t>& gradient_lut() {
  static const std::vector<std::uint16_t> lut = [] {
    std::vector<std::uint16_t> t(static_cast<std::size_t>(kGradRange) * kGradRange);
    for (int gy = -255; gy <= 255; ++gy) {
      for (int gx = -255; gx <= 255; ++gx) {
        int bin = 0;
        int mag = 0;
        gradient_bin(gx, gy, bin, mag);
        t[static_cast<std::size_t>(gy + 255) * kGradRange + (gx + 255)] =
            static_cast<std::uint16_t>((bin << 12) | mag);
      }
    }
    return t;
  }();
  return lut;
}

}  // namespace

void gradient_bin(int gx, int gy, int& bin, int& magnitude) {
  magnitude = static_cast<int>(std::lround(std::hypot(static_cast<double>(gx), gy)));
  double deg = std::atan2(static_cast<double>(gy), static_cast<double>(gx)) * 180.0 /
               std::numbers::pi;
  if (deg < 0.0) deg += 180.0;
  if (deg >= 180.0) deg -= 180.0;
  bin = std::clamp(static_cast<int>(deg / 20.0), 0, kHogBins - 1);
}

void IntegralHog::compute(const cv::Mat& grey) {
  CV_Assert(grey.empty() || grey.type() == CV_8UC1);
  width_ = grey.cols;
  height_ = grey.rows;
  const int stride = row_stride();
  data_.resize(static_cast<std::size_t>(height_ + 1) * stride);
  std::fill(data_.begin(), data_.begin() + stride, 0U);
  if (width_ == 0 || height_ == 0) return;
  const std::uint16_t* lut = gradient_lut().data();
  // Per row: scatter each pixel's magnitude into its bin and the total, then
  // prefix-sum along the row and add the row above.
  std::vector<std::uint32_t> delta(static_cast<std::size_t>(width_) * kHogChannels);
  std::vector<int> gx(width_);
  for (int y = 0; y < height_; ++y) {
    const std::uint8_t* row = grey.ptr<std::uint8_t>(y);
    const std::uint8_t* up = grey.ptr<std::uint8_t>(std::max(y - 1, 0));
    const std::uint8_t* down = grey.ptr<std::uint8_t>(std::min(y + 1, height_ - 1));
    if (width_ == 1) {
      gx[0] = 0;
    } else {
      gx[0] = row[1] - row[0];
      for (int x = 1; x + 1 < width_; ++x) gx[x] = row[x + 1] - row[x - 1];
      gx[width_ - 1] = row[width_ - 1] - row[width_ - 2];
    }
    std::fill(delta.begin(), delta.end(), 0U);
    std::uint32_t* d = delta.data();
    for (int x = 0; x < width_; ++x) {
      const int gy = static_cast<int>(down[x]) - static_cast<int>(up[x]);
      const std::uint16_t e = lut[(gy + 255) * kGradRange + (gx[x] + 255)];
      const std::uint32_t mag = e & 0xFFFU;
      d[x * kHogChannels + (e >> 12)] = mag;
      d[x * kHogChannels + kHogBins] = mag;
    }
    const std::uint32_t* prev = data_.data() + static_cast<std::size_t>(y) * stride;
    std::uint32_t* cur = data_.data() + static_cast<std::size_t>(y + 1) * stride;
    std::uint32_t acc[kHogChannels] = {};
    for (int c = 0; c < kHogChannels; ++c) cur[c] = 0U;
    for (int x = 0; x < width_; ++x) {
      const std::uint32_t* dx = d + x * kHogChannels;
      const std::uint32_t* p = prev + (x + 1) * kHogChannels;
      std::uint32_t* q = cur + (x + 1) * kHogChannels;
      for (int c = 0; c < kHogChannels; ++c) {
        acc[c] += dx[c];
        q[c] = p[c] + acc[c];
      }
    }
  }
}

std::uint32_t IntegralHog::rect_sum(int x, int y, int w, int h, int channel) const {
  return at(x + w, y + h)[channel] - at(x, y + h)[channel] - at(x + w, y)[channel] +
         at(x, y)[channel];
}

std::vector<Block> make_block_pool(int window_w_px, int window_h_px) {
  std::vector<Block> pool;
  for (int s = 8; s <= std::max(window_w_px, window_h_px); s += (s < 16 ? 4 : 8)) {
    const int shapes[3][2] = {{s, s}, {s, 2 * s}, {2 * s, s}};
    for (const auto& shape : shapes) {
      const int w = shape[0];
      const int h = shape[1];
      if (w > window_w_px || h > window_h_px) continue;
      const int step_x = std::max(4, w / 4);
      const int step_y = std::max(4, h / 4);
      for (int y = 0; y + h <= window_h_px; y += step_y) {
        for (int x = 0; x + w <= window_w_px; x += step_x) pool.push_back({x, y, w, h});
      }
    }
  }
  return pool;
}

cv::Rect scaled_block_rect(const Block& b, double scale) {
  const int x = static_cast<int>(std::lround(b.x * scale));
  const int y = static_cast<int>(std::lround(b.y * scale));
  const int hw = std::max(1, static_cast<int>(std::lround(b.w * scale * 0.5)));
  const int hh = std::max(1, static_cast<int>(std::lround(b.h * scale * 0.5)));
  return {x, y, 2 * hw, 2 * hh};
}

ScaledBlock scale_block(const Block& b, double scale, int row_stride) {
  const cv::Rect r = scaled_block_rect(b, scale);
  ScaledBlock sb;
  const int xs[3] = {r.x, r.x + r.width / 2, r.x + r.width};
  const int ys[3] = {r.y, r.y + r.height / 2, r.y + r.height};
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      sb.corner[j * 3 + i] =
          static_cast<std::ptrdiff_t>(ys[j]) * row_stride + static_cast<std::ptrdiff_t>(xs[i]) * kHogChannels;
    }
  }
  return sb;
}

void block_feature(const std::uint32_t* origin, const ScaledBlock& sb, float* out36) {
  const auto& c = sb.corner;
#if defined(__SSE2__)
  // Same arithmetic as the scalar path below, 4 lanes at a time: integer cell
  // sums (wrap-around exact), float conversion, one multiply by 1 / (total +
  // eps), IEEE sqrt: the features are bit-identical. Per corner three loads:
  // bins 0..3, 4..7 and 6..9 (bins 6, 7, 8 and the total).
  __m128i a[9];
  __m128i b[9];
  __m128i t[9];
  for (int k = 0; k < 9; ++k) {
    const std::uint32_t* p = origin + c[k];
    a[k] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    b[k] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 4));
    t[k] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 6));
  }
  const float total = static_cast<float>(origin[c[8] + kHogBins] - origin[c[6] + kHogBins] -
                                         origin[c[2] + kHogBins] + origin[c[0] + kHogBins]);
  const __m128 inv = _mm_set1_ps(1.0F / (total + kHogEps));
  auto cell_sum = [](const __m128i* v, int k00, int k01, int k10, int k11) {
    return _mm_add_epi32(_mm_sub_epi32(_mm_sub_epi32(v[k11], v[k10]), v[k01]), v[k00]);
  };
  auto feat = [&](__m128i sum) { return _mm_sqrt_ps(_mm_mul_ps(_mm_cvtepi32_ps(sum), inv)); };
  alignas(16) float buf[kBlockDims + 4];
  for (int cell = 0; cell < 4; ++cell) {
    const int cx = cell & 1;
    const int cy = cell >> 1;
    const int k00 = cy * 3 + cx;
    const int k01 = k00 + 1;
    const int k10 = k00 + 3;
    const int k11 = k00 + 4;
    float* o = buf + cell * kHogBins;
    // Lanes 6..9 first: lane 9 (the total) spills into the next cell's bin 0,
    // which the next stores overwrite (buf has 4 floats of slack at the end).
    _mm_storeu_ps(o + 6, feat(cell_sum(t, k00, k01, k10, k11)));
    _mm_storeu_ps(o, feat(cell_sum(a, k00, k01, k10, k11)));
    _mm_storeu_ps(o + 4, feat(cell_sum(b, k00, k01, k10, k11)));
  }
  std::memcpy(out36, buf, sizeof(float) * kBlockDims);
#else
  const float total = static_cast<float>(origin[c[8] + kHogBins] - origin[c[6] + kHogBins] -
                                         origin[c[2] + kHogBins] + origin[c[0] + kHogBins]);
  const float inv = 1.0F / (total + kHogEps);
  std::uint32_t sums[kBlockDims];
  for (int cell = 0; cell < 4; ++cell) {
    const int cx = cell & 1;
    const int cy = cell >> 1;
    const std::uint32_t* p00 = origin + c[cy * 3 + cx];
    const std::uint32_t* p01 = origin + c[cy * 3 + cx + 1];
    const std::uint32_t* p10 = origin + c[(cy + 1) * 3 + cx];
    const std::uint32_t* p11 = origin + c[(cy + 1) * 3 + cx + 1];
    for (int b = 0; b < kHogBins; ++b) sums[cell * kHogBins + b] = p11[b] - p10[b] - p01[b] + p00[b];
  }
  for (int i = 0; i < kBlockDims; ++i) out36[i] = std::sqrt(static_cast<float>(sums[i]) * inv);
#endif
}

}  // namespace twinsight::detect
