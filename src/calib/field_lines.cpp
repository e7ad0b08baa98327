#include "twinsight/calib/field_lines.hpp"

#include <algorithm>
#include <cmath>

namespace twinsight::calib {

std::vector<FieldSegment> field_segments(const FieldModel& f) {
  const double fl = f.length_m / 2, fw = f.width_m / 2;
  std::vector<FieldSegment> s = {{{-fl, -fw}, {fl, -fw}},
                                 {{-fl, fw}, {fl, fw}},
                                 {{-fl, -fw}, {-fl, fw}},
                                 {{fl, -fw}, {fl, fw}},
                                 {{0, -fw}, {0, fw}}};
  const double gw = f.goal_area_width_m / 2;
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    const double x0 = sgn * fl, x1 = sgn * (fl - f.goal_area_depth_m);
    s.push_back({{x1, -gw}, {x1, gw}});
    s.push_back({{x0, -gw}, {x1, -gw}});
    s.push_back({{x0, gw}, {x1, gw}});
  }
  return s;
}

double distance_to_lines_m(const FieldModel& f, const std::vector<FieldSegment>& segments,
                           cv::Point2d p) {
  double d = std::abs(std::hypot(p.x, p.y) - f.centre_circle_radius_m);
  for (const FieldSegment& s : segments) {
    const cv::Point2d v = s.b - s.a;
    const double l2 = v.dot(v);
    const double t = l2 > 0 ? std::clamp((p - s.a).dot(v) / l2, 0.0, 1.0) : 0.0;
    const cv::Point2d q = s.a + t * v;
    d = std::min(d, std::hypot(p.x - q.x, p.y - q.y));
  }
  return d;
}

}  // namespace twinsight::calib
