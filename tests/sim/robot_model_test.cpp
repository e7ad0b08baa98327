#include "twinsight/sim/robot_model.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace twinsight::sim {
namespace {

const std::string kDir = std::string(TWINSIGHT_SOURCE_DIR) + "/data/robot_model/igus_op/";

TEST(Stl, LoadsRealMesh) {
  const TriMesh m = load_binary_stl(kDir + "meshes/neck_link.STL");
  EXPECT_EQ(m.triangles.size(), (48684U - 84U) / 50U);
  const Bounds b = mesh_bounds(m);
  const Eigen::Vector3f size = b.max - b.min;
  // A servo-sized part: a few centimetres in every direction, in metres.
  EXPECT_GT(size.minCoeff(), 0.005F);
  EXPECT_LT(size.maxCoeff(), 0.15F);
}

TEST(Stl, MissingFileNamesIt) {
  try {
    (void)load_binary_stl("/nonexistent/x.stl");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.stl"), std::string::npos);
  }
}

TEST(Stl, ClusteringReducesTriangles) {
  const TriMesh m = load_binary_stl(kDir + "meshes/trunk_link.stl");
  const TriMesh s = simplify_by_clustering(m, 0.012F);
  EXPECT_LT(s.triangles.size(), m.triangles.size() / 5);
  EXPECT_GT(s.triangles.size(), 50U);
  const Bounds a = mesh_bounds(m), b = mesh_bounds(s);
  EXPECT_LT((a.max - b.max).norm(), 0.02F);
  EXPECT_LT((a.min - b.min).norm(), 0.02F);
}

TEST(Urdf, JointsAndEyeMask) {
  const Urdf u = parse_urdf(kDir + "igus_op.urdf");
  int continuous = 0, fixed = 0;
  for (const auto& j : u.joints) {
    continuous += j.type == JointType::kContinuous ? 1 : 0;
    fixed += j.type == JointType::kFixed ? 1 : 0;
  }
  EXPECT_EQ(continuous, 20);
  EXPECT_EQ(fixed, 3);
  EXPECT_EQ(u.root_link, "trunk_link");
  bool eye_mask = false;
  for (const auto& l : u.links) {
    for (const auto& v : l.visuals) {
      if (v.mesh_file.find("eye_mask") != std::string::npos) {
        eye_mask = true;
        EXPECT_TRUE(v.from_comment);
        EXPECT_EQ(v.material, "orange");
        EXPECT_GT(v.rgba[0], 0.9F);
      }
    }
  }
  EXPECT_TRUE(eye_mask);
  const Urdf without = parse_urdf(kDir + "igus_op.urdf", UrdfOptions{false});
  std::size_t n = 0;
  for (const auto& l : without.links) n += l.visuals.size();
  std::size_t m = 0;
  for (const auto& l : u.links) m += l.visuals.size();
  EXPECT_EQ(n + 1, m);
}

TEST(RobotModel, StandsAbout90CmAtZeroAngles) {
  const RobotModel model = RobotModel::load(default_urdf_path(), 0.012F);
  EXPECT_EQ(model.joint_names().size(), 20U);
  EXPECT_LT(model.triangle_count(), 8000U);
  EXPECT_GT(model.triangle_count(), 1000U);
  const auto t = model.forward_kinematics(std::vector<double>(20, 0.0));
  float zmin = std::numeric_limits<float>::max(), zmax = -zmin;
  for (const auto& p : model.parts()) {
    const Eigen::Isometry3f tf = t[static_cast<std::size_t>(p.link)].cast<float>();
    for (const auto& v : p.mesh.vertices) {
      const float z = (tf * v).z();
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
    }
  }
  EXPECT_NEAR(zmax - zmin, 0.90F, 0.03F);
}

}  // namespace
}  // namespace twinsight::sim
