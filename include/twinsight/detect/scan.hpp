// The window grid of one pyramid level at one window scale, as the runtime
// scans it: a fine grid, optionally screened by a coarse grid that runs only
// the first stages. Shared by Detector and the trainer's hard-negative mining,
// so the trainer mines exactly the windows the runtime evaluates. Header-only,
// pure; thread-compatible (the caller owns the pass buffer).
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "twinsight/detect/cascade.hpp"

namespace twinsight::detect {

/// Window origins (level px) with every block of `m` at `scale` inside a
/// `cols` x `rows` level: x in [0, span_x], y in [0, span_y] (negative: none).
inline void window_span(const CascadeModel& m, double scale, int cols, int rows, int& span_x,
                        int& span_y) {
  int ext_x = 0;
  int ext_y = 0;
  for (const Block& b : m.blocks) {
    const cv::Rect r = scaled_block_rect(b, scale);
    ext_x = std::max(ext_x, r.x + r.width);
    ext_y = std::max(ext_y, r.y + r.height);
  }
  span_x = cols - ext_x;
  span_y = rows - ext_y;
}

struct ScanGrid {
  int step = 1;           ///< Fine grid step, level px (>= 1).
  int coarse_step = 0;    ///< Coarse screening grid step, level px; <= step: no screening.
  int refine_stages = 3;  ///< Stages a coarse window must pass for its cells to be refined.
  int offset_x = 0;       ///< Grid origin, level px (the runtime: 0, 0).
  int offset_y = 0;
};

/// Calls full(x, y) (level px) for every fine-grid window origin the runtime
/// runs the whole cascade on: all of them without screening; else those of
/// the coarse cells with a corner that passes the first refine_stages stages
/// (+-1 coarse step around every passing coarse window). Visits in the
/// runtime's order. Returns the number of coarse windows evaluated.
template <typename Full>
long long scan_level(const CascadeModel& m, const ScaledModel& sm, const IntegralHog& hog,
                     int span_x, int span_y, const ScanGrid& g, std::vector<std::uint8_t>& pass,
                     Full&& full) {
  const int ox = g.offset_x;
  const int oy = g.offset_y;
  span_x -= ox;
  span_y -= oy;
  if (span_x < 0 || span_y < 0) return 0;
  const int step = std::max(1, g.step);
  const int cstep = g.coarse_step;
  if (cstep <= step) {
    for (int y = 0; y <= span_y; y += step) {
      for (int x = 0; x <= span_x; x += step) full(ox + x, oy + y);
    }
    return 0;
  }
  const int ncx = span_x / cstep + 1;
  const int ncy = span_y / cstep + 1;
  pass.assign(static_cast<std::size_t>(ncx + 1) * (ncy + 1), 0);
  const int k = std::min(g.refine_stages, static_cast<int>(m.stages.size()));
  for (int j = 0; j < ncy; ++j) {
    for (int i = 0; i < ncx; ++i) {
      float margin = 0.0F;
      const bool ok = eval_cascade(m, sm, hog.at(ox + i * cstep, oy + j * cstep), k, margin) >= k;
      pass[static_cast<std::size_t>(j) * (ncx + 1) + i] = ok ? 1 : 0;
    }
  }
  for (int j = 0; j < ncy; ++j) {
    for (int i = 0; i < ncx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * (ncx + 1) + i;
      if (!(pass[c] | pass[c + 1] | pass[c + ncx + 1] | pass[c + ncx + 2])) continue;
      // Cells touching a passing corner from the left/top are covered by its
      // own cell and the ones before it.
      const int y_end = std::min((j + 1) * cstep, span_y + 1);
      const int x_end = std::min((i + 1) * cstep, span_x + 1);
      for (int y = j * cstep; y < y_end; y += step) {
        for (int x = i * cstep; x < x_end; x += step) full(ox + x, oy + y);
      }
    }
  }
  return static_cast<long long>(ncx) * ncy;
}

}  // namespace twinsight::detect
