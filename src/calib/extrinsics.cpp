#include "twinsight/calib/extrinsics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "twinsight/calib/board.hpp"
#include "twinsight/geometry/rotation.hpp"

namespace twinsight::calib {
namespace {

using Params = Eigen::Matrix<double, 6, 1>;  ///< x, y, yaw, height, pitch, roll.

constexpr double kMissPx = 100.0;  ///< Residual of a ray that does not reach the ground.

FieldCameraPose to_pose(const Params& p) {
  return {p[0], p[1], p[2], p[3], p[4], p[5]};
}

Params to_params(const FieldCameraPose& c) {
  Params p;
  p << c.x_m, c.y_m, c.yaw_rad, c.height_m, c.pitch_rad, c.roll_rad;
  return p;
}

/// Residuals of the line points for a pose: the ground distance of each point's ray to the
/// nearest model line, over the ray's length, times fx (about pixels across the line).
class LineCost {
 public:
  LineCost(const std::vector<cv::Point2f>& px, const geometry::CameraCalibration& c,
           const FieldModel& field)
      : field_(field), segments_(field_segments(field)), f_px_(c.camera_matrix(0, 0)) {
    std::vector<cv::Point2f> normalised;
    cv::undistortPoints(px, normalised, c.camera_matrix, c.distortion, cv::noArray(),
                        cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50,
                                         1e-10));
    for (const cv::Point2f& n : normalised) rays_.emplace_back(n.x, n.y, 1.0);
  }

  [[nodiscard]] std::size_t size() const { return rays_.size(); }

  /// Residual of every `stride`-th point, appended to `out` (cleared first).
  void residuals(const Params& p, std::size_t stride, std::vector<double>& out) const {
    out.clear();
    const cv::Matx33d r0(0, 0, 1, -1, 0, 0, 0, -1, 0);  // optical axes -> observer axes
    const cv::Matx33d r = geometry::rot_z(p[2]) * geometry::rot_y(p[4]) *
                          geometry::rot_x(p[5]) * r0;
    for (std::size_t i = 0; i < rays_.size(); i += stride) {
      const cv::Vec3d d = r * rays_[i];
      if (d[2] > -1e-6 || p[3] <= 0.0) {
        out.push_back(kMissPx);
        continue;
      }
      const double t = p[3] / -d[2];
      const double range = t * cv::norm(d);
      const cv::Point2d g(p[0] + t * d[0], p[1] + t * d[1]);
      out.push_back(std::min(kMissPx, f_px_ * distance_to_lines_m(field_, segments_, g) / range));
    }
  }

  /// Mean Cauchy loss log(1 + (r / sigma)^2) over every `stride`-th point.
  [[nodiscard]] double robust(const Params& p, double sigma_px, std::size_t stride) const {
    std::vector<double> r;
    residuals(p, stride, r);
    double sum = 0.0;
    for (const double v : r) sum += std::log1p((v / sigma_px) * (v / sigma_px));
    return r.empty() ? 0.0 : sum / static_cast<double>(r.size());
  }

 private:
  FieldModel field_;
  std::vector<FieldSegment> segments_;
  double f_px_;
  std::vector<cv::Vec3d> rays_;
};

/// Minimises f from x0 (Nelder-Mead, initial simplex x0 + step_i e_i).
template <typename F>
Params nelder_mead(F f, const Params& x0, const Params& step, int max_evals) {
  std::array<Params, 7> x;
  std::array<double, 7> fx{};
  for (int i = 0; i < 7; ++i) {
    x[i] = x0;
    if (i > 0) x[i][i - 1] += step[i - 1];
    fx[i] = f(x[i]);
  }
  for (int evals = 7; evals < max_evals;) {
    std::array<int, 7> order{};
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    const int best = order[0], worst = order[6], second = order[5];
    if (fx[worst] - fx[best] < 1e-10) break;
    Params centre = Params::Zero();
    for (int i = 0; i < 6; ++i) centre += x[order[i]] / 6.0;
    const Params xr = centre + (centre - x[worst]);
    const double fr = f(xr);
    ++evals;
    if (fr < fx[best]) {
      const Params xe = centre + 2.0 * (centre - x[worst]);
      const double fe = f(xe);
      ++evals;
      x[worst] = fe < fr ? xe : xr;
      fx[worst] = std::min(fe, fr);
    } else if (fr < fx[second]) {
      x[worst] = xr;
      fx[worst] = fr;
    } else {
      const Params xc = centre + 0.5 * (x[worst] - centre);
      const double fc = f(xc);
      ++evals;
      if (fc < fx[worst]) {
        x[worst] = xc;
        fx[worst] = fc;
      } else {
        for (int i = 0; i < 7; ++i) {
          if (i == best) continue;
          x[i] = x[best] + 0.5 * (x[i] - x[best]);
          fx[i] = f(x[i]);
          ++evals;
        }
      }
    }
  }
  return x[static_cast<std::size_t>(std::min_element(fx.begin(), fx.end()) - fx.begin())];
}

/// The `keep` best of `candidates` by the robust cost at `sigma_px` on every `stride`-th point.
std::vector<Params> best_of(const LineCost& cost, const std::vector<Params>& candidates,
                            double sigma_px, std::size_t stride, std::size_t keep) {
  std::vector<std::pair<double, std::size_t>> scored;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    scored.emplace_back(cost.robust(candidates[i], sigma_px, stride), i);
  }
  const std::size_t n = std::min(keep, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + static_cast<long>(n), scored.end());
  std::vector<Params> best;
  for (std::size_t i = 0; i < n; ++i) best.push_back(candidates[scored[i].second]);
  return best;
}

/// The `keep` best poses of a search around the guess (roll at the guess's): height and
/// pitch on a grid with the field pose of the guess, then, for the best of those, the
/// field pose on a grid around the guess.
std::vector<Params> coarse_search(const LineCost& cost, const FieldCameraPose& guess,
                                  const ExtrinsicsSearch& s, std::size_t keep) {
  const std::size_t stride = std::max<std::size_t>(1, cost.size() / 200);
  const Params g = to_params(guess);
  std::vector<Params> grid;
  for (double h = s.height_min_m; h <= s.height_max_m + 1e-9; h += 0.05) {
    for (double pitch = s.pitch_min_rad; pitch <= s.pitch_max_rad + 1e-9; pitch += 0.0125) {
      Params p = g;
      p[3] = h;
      p[4] = pitch;
      grid.push_back(p);
    }
  }
  std::vector<Params> around;
  for (const Params& hp : best_of(cost, grid, 20.0, stride, 10)) {
    for (int ix = -4; ix <= 4; ++ix) {
      for (int iy = -4; iy <= 4; ++iy) {
        for (int iyaw = -4; iyaw <= 4; ++iyaw) {
          Params p = hp;
          p[0] += ix * s.xy_range_m / 4.0;
          p[1] += iy * s.xy_range_m / 4.0;
          p[2] += iyaw * s.yaw_range_rad / 4.0;
          around.push_back(p);
        }
      }
    }
  }
  return best_of(cost, around, 10.0, stride, keep);
}

/// Iteratively reweighted Levenberg-Marquardt on all points (Cauchy weights, sigma_px).
Params refine(const LineCost& cost, Params p, double sigma_px, std::size_t stride) {
  std::vector<double> r, rp, rm;
  double lambda = 1e-3;
  const Params h = (Params() << 1e-5, 1e-5, 1e-6, 1e-5, 1e-6, 1e-6).finished();
  for (int it = 0; it < 20; ++it) {
    cost.residuals(p, stride, r);
    const auto n = static_cast<Eigen::Index>(r.size());
    Eigen::MatrixXd j(n, 6);
    for (int k = 0; k < 6; ++k) {
      Params a = p, b = p;
      a[k] += h[k];
      b[k] -= h[k];
      cost.residuals(a, stride, rp);
      cost.residuals(b, stride, rm);
      for (Eigen::Index i = 0; i < n; ++i) j(i, k) = (rp[i] - rm[i]) / (2.0 * h[k]);
    }
    Eigen::VectorXd w(n), res(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      res[i] = r[static_cast<std::size_t>(i)];
      w[i] = res[i] >= kMissPx ? 0.0 : 1.0 / (1.0 + (res[i] / sigma_px) * (res[i] / sigma_px));
    }
    const Eigen::MatrixXd jtw = j.transpose() * w.asDiagonal();
    Eigen::Matrix<double, 6, 6> a = jtw * j;
    a.diagonal() *= 1.0 + lambda;
    const Params step = a.ldlt().solve(-(jtw * res));
    const Params next = p + step;
    if (cost.robust(next, sigma_px, stride) < cost.robust(p, sigma_px, stride)) {
      p = next;
      lambda = std::max(1e-7, lambda / 10.0);
      if (step.norm() < 1e-9) break;
    } else {
      lambda *= 10.0;
    }
  }
  return p;
}

}  // namespace

namespace {

/// Coarse search, Nelder-Mead from the best starts, refinement; the result's figures.
ExtrinsicsResult search_and_fit(const LineCost& cost, const FieldCameraPose& guess,
                                const ExtrinsicsSearch& search, std::size_t starts) {
  auto stride_for = [&](std::size_t points) {
    return std::max<std::size_t>(1, cost.size() / points);
  };
  const Params step = (Params() << 0.2, 0.2, 0.05, 0.1, 0.03, 0.02).finished();
  Params best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const Params& start : coarse_search(cost, guess, search, starts)) {
    Params p = nelder_mead(
        [&](const Params& q) { return cost.robust(q, 8.0, stride_for(500)); }, start, step, 800);
    p = nelder_mead([&](const Params& q) { return cost.robust(q, 2.0, stride_for(1500)); }, p,
                    step / 4, 800);
    const double c = cost.robust(p, 2.0, stride_for(1500));
    if (c < best_cost) {
      best_cost = c;
      best = p;
    }
  }
  best = refine(cost, best, 1.5, stride_for(6000));
  ExtrinsicsResult out;
  out.pose = to_pose(best);
  out.line_pixels = static_cast<int>(cost.size());
  std::vector<double> r;
  cost.residuals(best, 1, r);
  double sum2 = 0.0;
  int inliers = 0;
  for (const double v : r) {
    if (v < 3.0) {
      sum2 += v * v;
      ++inliers;
    }
  }
  out.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(r.size());
  out.residual_px = inliers > 0 ? std::sqrt(sum2 / inliers) : kMissPx;
  return out;
}

}  // namespace

ExtrinsicsResult fit_extrinsics(const std::vector<cv::Point2f>& line_px,
                                const geometry::CameraCalibration& calibration,
                                const FieldModel& field, const FieldCameraPose& guess,
                                const ExtrinsicsSearch& search) {
  if (line_px.size() < 50) {
    throw CalibError("extrinsics: " + std::to_string(line_px.size()) +
                     " field-line points found, need at least 50 (is the field in view?)");
  }
  const LineCost cost(line_px, calibration, field);
  ExtrinsicsResult out = search_and_fit(cost, guess, search, 8);
  if (out.inlier_fraction < 0.6) {  // a poor fit: search twice as wide, from more starts
    ExtrinsicsSearch wide = search;
    wide.xy_range_m *= 2.0;
    wide.yaw_range_rad *= 2.0;
    const ExtrinsicsResult second = search_and_fit(cost, guess, wide, 16);
    if (second.inlier_fraction > out.inlier_fraction) out = second;
  }
  if (out.inlier_fraction < 1.0 / 3.0) {
    throw CalibError("extrinsics: the best fit explains only " +
                     std::to_string(static_cast<int>(100.0 * out.inlier_fraction)) +
                     " % of the field-line points (check the guess, the field size and the "
                     "calibration)");
  }
  return out;
}

cv::Mat draw_field_overlay(const cv::Mat& bgr, const geometry::CameraCalibration& calibration,
                           const FieldModel& field, const FieldCameraPose& pose) {
  cv::Mat out = bgr.clone();
  const geometry::CameraModel camera(calibration,
                                     {pose.height_m, pose.pitch_rad, pose.roll_rad, 0.0});
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  auto draw = [&](cv::Point2d p) {
    const cv::Point2d rel(c * (p.x - pose.x_m) + s * (p.y - pose.y_m),
                          -s * (p.x - pose.x_m) + c * (p.y - pose.y_m));
    const auto px = camera.ground_to_pixel(rel);
    if (px && px->inside(cv::Rect2f(0, 0, static_cast<float>(out.cols),
                                    static_cast<float>(out.rows)))) {
      cv::circle(out, *px, 1, cv::Scalar(255, 0, 255), cv::FILLED);
    }
  };
  for (const FieldSegment& seg : field_segments(field)) {
    const int n = static_cast<int>(cv::norm(seg.b - seg.a) / 0.02) + 1;
    for (int i = 0; i <= n; ++i) draw(seg.a + (seg.b - seg.a) * (static_cast<double>(i) / n));
  }
  for (int i = 0; i < 360; ++i) {
    const double a = i * CV_PI / 180.0;
    draw(field.centre_circle_radius_m * cv::Point2d(std::cos(a), std::sin(a)));
  }
  return out;
}

}  // namespace twinsight::calib
