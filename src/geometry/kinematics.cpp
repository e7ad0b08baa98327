#include "twinsight/geometry/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "twinsight/core/angle.hpp"
#include "twinsight/geometry/rotation.hpp"

namespace twinsight::geometry {
namespace {

struct Rigid {
  cv::Matx33d r = cv::Matx33d::eye();
  cv::Vec3d t{0.0, 0.0, 0.0};
  Rigid operator*(const Rigid& o) const { return {r * o.r, r * o.t + t}; }
};

Rigid from_origin(const Origin& o) {
  return {rot_z(o.rpy_rad[2]) * rot_y(o.rpy_rad[1]) * rot_x(o.rpy_rad[0]),
          {o.xyz_m[0], o.xyz_m[1], o.xyz_m[2]}};
}

void read_triple(const config::Map& m, const std::string& key, std::array<double, 3>& out,
                 double limit) {
  std::vector<double> v(out.begin(), out.end());
  m.read(key, v, 3, -limit, limit);
  for (std::size_t i = 0; i < 3; ++i) out[i] = v[i];
}

}  // namespace

namespace {

/// A triple of an Origin as a 3-number key, each in [-limit, limit].
void add_triple(config::Section<KinematicChainConfig>& s, const std::string& key,
                std::array<double, 3> Origin::*field, Origin KinematicChainConfig::*origin,
                double limit, const std::string& unit, const std::string& doc) {
  s.custom(
      key,
      [=](const config::Map& m, KinematicChainConfig& c) {
        read_triple(m, key, (c.*origin).*field, limit);
      },
      [=](const KinematicChainConfig& c) {
        const std::array<double, 3>& v = (c.*origin).*field;
        return config::format_value(std::vector<double>(v.begin(), v.end()));
      },
      "each " + config::range_text(-limit, limit), unit, doc);
}

}  // namespace

const config::Section<KinematicChainConfig>& kinematic_chain_config_schema() {
  using K = KinematicChainConfig;
  static const auto s = [] {
    config::Section<K> s;
    add_triple(s, "neck_xyz_m", &Origin::xyz_m, &K::neck, 2.0, "m", "neck_yaw origin in trunk_link");
    add_triple(s, "neck_rpy_rad", &Origin::rpy_rad, &K::neck, kTwoPi, "rad",
               "... its roll, pitch, yaw");
    add_triple(s, "head_xyz_m", &Origin::xyz_m, &K::head, 2.0, "m", "head_pitch origin in neck_link");
    add_triple(s, "head_rpy_rad", &Origin::rpy_rad, &K::head, kTwoPi, "rad", "...");
    add_triple(s, "camera_xyz_m", &Origin::xyz_m, &K::camera, 2.0, "m",
               "camera_joint origin in head_link");
    add_triple(s, "camera_rpy_rad", &Origin::rpy_rad, &K::camera, kTwoPi, "rad",
               "... (optical frame: z forward, x right, y down)");
    s.number("trunk_height_m", &K::trunk_height_m, 0.05, 3.0, "m",
             "trunk_link origin above the ground, standing (sole at -0.562 in the URDF)")
        .number("trunk_pitch_rad", &K::trunk_pitch_rad, -kPi / 2, kPi / 2, "rad",
                "nominal posture when the trunk angles are not received (flagged), > 0 leans "
                "forward")
        .number("trunk_roll_rad", &K::trunk_roll_rad, -kPi / 2, kPi / 2, "rad",
                "... > 0 leans right");
    return s;
  }();
  return s;
}

KinematicChainConfig parse_kinematic_chain_config(const config::Map& m) {
  return kinematic_chain_config_schema().parse(m);
}

ChainInput nominal_input(const KinematicChainConfig& chain, double pan_rad, double tilt_rad) {
  return {pan_rad, tilt_rad, chain.trunk_pitch_rad, chain.trunk_roll_rad, chain.trunk_height_m};
}

ChainPose camera_pose_from_chain(const KinematicChainConfig& chain, const ChainInput& in) {
  const Rigid trunk{rot_y(in.trunk_pitch_rad) * rot_x(in.trunk_roll_rad),
                    {0.0, 0.0, in.trunk_height_m}};
  const Rigid pan{rot_z(in.pan_rad), {0.0, 0.0, 0.0}};
  const Rigid tilt{rot_y(in.tilt_rad), {0.0, 0.0, 0.0}};
  const Rigid optical = trunk * from_origin(chain.neck) * pan * from_origin(chain.head) * tilt *
                        from_origin(chain.camera);
  // CameraModel: R_obs_cam = Rz(yaw) Ry(pitch) Rx(roll) R0, R0 = optical axes -> observer axes.
  const cv::Matx33d r0(0, 0, 1, -1, 0, 0, 0, -1, 0);
  const cv::Matx33d m = optical.r * r0.t();
  ChainPose p;
  p.camera.height_m = optical.t[2];
  p.camera.yaw_rad = std::atan2(m(1, 0), m(0, 0));
  p.camera.pitch_rad = std::asin(std::clamp(-m(2, 0), -1.0, 1.0));
  p.camera.roll_rad = std::atan2(m(2, 1), m(2, 2));
  p.offset_x_m = optical.t[0];
  p.offset_y_m = optical.t[1];
  return p;
}

}  // namespace twinsight::geometry
