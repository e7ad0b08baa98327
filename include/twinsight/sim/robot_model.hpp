// The robot model: URDF parsing (links, joints, visuals, materials), meshes
// loaded from binary STL and simplified at load, and forward kinematics.
// Loading throws std::runtime_error naming the file (start-up only); the
// loaded model is immutable and thread-compatible (FK is a const, pure call).
// Units: metres, radians. Frames: URDF link frames, trunk_link as root.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "twinsight/sim/mesh.hpp"

namespace twinsight::sim {

enum class JointType : std::uint8_t { kFixed, kContinuous, kRevolute, kPrismatic };

struct UrdfVisual {
  std::string mesh_file;  ///< As written in the URDF (relative to it).
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< Link <- mesh.
  std::string material;
  Eigen::Vector4f rgba = Eigen::Vector4f(0.7F, 0.7F, 0.7F, 1.0F);
  bool from_comment = false;  ///< Restored from a commented-out <visual>.
};

struct UrdfLink {
  std::string name;
  std::vector<UrdfVisual> visuals;
};

struct UrdfJoint {
  std::string name;
  JointType type = JointType::kFixed;
  std::string parent, child;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< Parent <- child at q = 0.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
};

struct Urdf {
  std::string name;
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;
  std::string root_link;  ///< The link that is no joint's child.
  std::map<std::string, Eigen::Vector4f> materials;
};

struct UrdfOptions {
  /// Restore <visual> blocks that the file comments out (the igus eye mask).
  bool restore_commented_visuals = true;
};

/// Parses a URDF file. Throws std::runtime_error naming the file on failure.
Urdf parse_urdf(const std::string& path, const UrdfOptions& options = {});

/// One drawable part: a simplified mesh in its link's frame (visual origin applied).
struct RobotPart {
  int link = 0;  ///< Index into RobotModel::link_names().
  TriMesh mesh;
  Eigen::Vector3f rgb = Eigen::Vector3f(0.8F, 0.8F, 0.8F);  ///< Linear 0..1.
  std::string material;
};

class RobotModel {
 public:
  /// Loads the URDF and its meshes, simplifying each mesh with `cluster_cell_m`
  /// (0 = keep raw meshes).
  static RobotModel load(const std::string& urdf_path, float cluster_cell_m,
                         const UrdfOptions& options = {});

  [[nodiscard]] const Urdf& urdf() const { return urdf_; }
  [[nodiscard]] const std::vector<std::string>& link_names() const { return link_names_; }
  /// Movable joints in URDF order; joint angle vectors are indexed like this.
  [[nodiscard]] const std::vector<std::string>& joint_names() const { return joint_names_; }
  /// Index of a movable joint, -1 if unknown.
  [[nodiscard]] int joint_index(const std::string& name) const;
  [[nodiscard]] int link_index(const std::string& name) const;
  [[nodiscard]] const std::vector<RobotPart>& parts() const { return parts_; }
  [[nodiscard]] std::size_t triangle_count() const;

  /// Root (trunk) <- link transforms for the given joint angles (size
  /// joint_names().size(); missing entries count as 0).
  [[nodiscard]] std::vector<Eigen::Isometry3d> forward_kinematics(
      const std::vector<double>& q) const;

 private:
  Urdf urdf_;
  std::vector<std::string> link_names_;
  std::vector<std::string> joint_names_;
  std::vector<RobotPart> parts_;
  // Joints in topological order: (joint index in urdf_, parent link, child link, movable index).
  struct FkStep {
    int joint;
    int parent;
    int child;
    int q_index;
  };
  std::vector<FkStep> fk_order_;
  int root_ = 0;
};

/// The default model: robot_model/igus_op/igus_op.urdf under data_layout().data_dir
/// (the source tree's data/ or the installed share dir, core/paths.hpp).
std::string default_urdf_path();

}  // namespace twinsight::sim
