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

KinematicChainConfig parse_kinematic_chain_config(const config::Map& m) {
  KinematicChainConfig c;
  read_triple(m, "neck_xyz_m", c.neck.xyz_m, 2.0);
  read_triple(m, "neck_rpy_rad", c.neck.rpy_rad, kTwoPi);
  read_triple(m, "head_xyz_m", c.head.xyz_m, 2.0);
  read_triple(m, "head_rpy_rad", c.head.rpy_rad, kTwoPi);
  read_triple(m, "camera_xyz_m", c.camera.xyz_m, 2.0);
  read_triple(m, "camera_rpy_rad", c.camera.rpy_rad, kTwoPi);
  m.read("trunk_height_m", c.trunk_height_m, 0.05, 3.0);
  m.read("trunk_pitch_rad", c.trunk_pitch_rad, -kPi / 2, kPi / 2);
  m.read("trunk_roll_rad", c.trunk_roll_rad, -kPi / 2, kPi / 2);
  m.finish();
  return c;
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
