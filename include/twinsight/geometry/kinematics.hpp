// The camera's kinematic chain on a walking robot (docs/observer_state.md), as a pure function:
// trunk angles + trunk height + head joints -> geometry::CameraPose.
//
//   ground --(trunk_height_m, trunk pitch, roll)--> trunk_link
//          --neck origin--> neck_yaw (revolute about z, pan) --> neck_link
//          --head origin--> head_pitch (revolute about y, tilt) --> head_link
//          --camera origin (fixed)--> camera_optical (z forward, x right, y down)
//
// Each origin is a URDF <origin>: translation xyz (m) in the parent frame, then rotation
// R = Rz(yaw) Ry(pitch) Rx(roll) from rpy (rad). The defaults are the igus Humanoid Open
// Platform's published URDF (robot_model/igus_op/igus_op.urdf: joints neck_yaw, head_pitch,
// camera_joint); docs/observer_state.md lists them.
//
// Frames: the observer frame has its x axis along the trunk's forward direction projected on
// the ground (trunk yaw = 0), z up, origin on the ground below the trunk_link origin. The
// returned CameraPose is relative to the ground point below the camera (CameraModel's
// convention), and offset_{x,y}_m is where that point lies in the observer frame; ground
// points from CameraModel plus that offset are relative to the robot.
// Pure functions and plain data; thread-compatible.
#pragma once
#include <array>

#include "twinsight/config/schema.hpp"
#include "twinsight/geometry/camera.hpp"

namespace twinsight::geometry {

/// A URDF joint origin: translation (m), then roll/pitch/yaw (rad).
struct Origin {
  std::array<double, 3> xyz_m{};
  std::array<double, 3> rpy_rad{};
};

/// `kinematics:` section: the chain and the nominal posture used when the robot does not
/// send its trunk angles (flagged as missing in the output, never silently).
struct KinematicChainConfig {
  Origin neck{{-0.0284999999999998, 0.0, 0.1365}, {0.0, 0.0, -0.145633370434016}};
  Origin head{{0.0, 0.0, 0.0504999999999999}, {0.0, 0.0, 0.145633370434016}};
  Origin camera{{0.0735836299363487, -0.0320999963345818, 0.070595781755363},
                {-1.60399263964928, 0.0, -1.57079632679489}};
  double trunk_height_m = 0.562;  ///< trunk_link origin above the ground, standing.
  double trunk_pitch_rad = 0.0;   ///< Nominal posture: > 0 leans forward.
  double trunk_roll_rad = 0.0;    ///< > 0 leans to the right (REP 103 roll about +x).
};

/// Keys: neck_xyz_m, head_xyz_m, camera_xyz_m (3 numbers each, [-2, 2]), neck_rpy_rad,
/// head_rpy_rad, camera_rpy_rad (3 numbers each, [-2 pi, 2 pi]), trunk_height_m [0.05, 3],
/// trunk_pitch_rad, trunk_roll_rad [-pi/2, pi/2]. Calls m.finish().
KinematicChainConfig parse_kinematic_chain_config(const config::Map& m);
/// The `kinematics:` section's keys.
const config::Section<KinematicChainConfig>& kinematic_chain_config_schema();

/// The chain's variable inputs. Radians, metres.
struct ChainInput {
  double pan_rad = 0.0;   ///< neck_yaw: > 0 turns the head left.
  double tilt_rad = 0.0;  ///< head_pitch: > 0 looks down.
  double trunk_pitch_rad = 0.0;
  double trunk_roll_rad = 0.0;
  double trunk_height_m = 0.562;
};

/// The camera as the chain places it. Plain data.
struct ChainPose {
  CameraPose camera;          ///< Height, pitch, roll, yaw of the optical frame.
  double offset_x_m = 0.0;    ///< Ground point below the camera, observer frame.
  double offset_y_m = 0.0;
};

/// Forward kinematics. Pure. Roll and yaw come out of a ZYX decomposition of the optical
/// frame's rotation, so |pitch| < pi/2 is assumed (a camera not looking straight down).
ChainPose camera_pose_from_chain(const KinematicChainConfig& chain, const ChainInput& in);

/// The nominal posture of `chain` with the given head joints.
ChainInput nominal_input(const KinematicChainConfig& chain, double pan_rad, double tilt_rad);

}  // namespace twinsight::geometry
