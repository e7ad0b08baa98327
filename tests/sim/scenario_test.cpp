#include "twinsight/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "twinsight/sim/camera.hpp"

namespace twinsight::sim {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    (void)parse_scenario(config::Map::load_string(yaml, "broken.yaml"));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, AllFilesParse) {
  const auto files = scenario_files();
  ASSERT_GE(files.size(), 6U);
  int train = 0, eval = 0;
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const Scenario s = load_scenario(f);
    EXPECT_FALSE(s.name.empty());
    EXPECT_GE(s.robots.size(), 1U);
    EXPECT_LE(s.robots.size(), 6U);
    EXPECT_GT(s.frame_count(), 0);
    (s.use == ScenarioUse::kTrain ? train : eval) += 1;
  }
  EXPECT_GE(train, 1);
  EXPECT_GE(eval, 6);
}

TEST(Scenario, ErrorsNameFileAndKey) {
  const std::string base = "robots:\n  - {id: 1}\n";
  std::string e = error_of(base + "effects: {noise_sigma: -3}\n");
  EXPECT_NE(e.find("broken.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("effects.noise_sigma"), std::string::npos) << e;
  e = error_of("robots:\n  - {id: 1, speeed_mps: 3}\n");
  EXPECT_NE(e.find("speeed_mps"), std::string::npos) << e;
  e = error_of(base + "network: {outage_min_s: 5, outage_max_s: 2}\n");
  EXPECT_NE(e.find("network.outage_max_s"), std::string::npos) << e;
  e = error_of("robots:\n  - {id: 1, script: [{action: dance}]}\n");
  EXPECT_NE(e.find("action"), std::string::npos) << e;
  e = error_of("robots:\n  - {id: 1}\n  - {id: 1}\n");
  EXPECT_NE(e.find("robots"), std::string::npos) << e;
  e = error_of(base + "colour: red\n");
  EXPECT_NE(e.find("colour"), std::string::npos) << e;
  EXPECT_EQ(error_of(base), "");
}

TEST(Camera, ProjectUndistortRoundTrip) {
  ObserverPose pose;
  pose.cam_pitch_rad = 0.3;
  const SimCamera cam(CameraIntrinsics{}, pose);
  for (const Eigen::Vector3f& p :
       {Eigen::Vector3f(2.0F, 0.5F, 0.0F), Eigen::Vector3f(1.5F, -1.2F, 0.3F),
        Eigen::Vector3f(4.0F, 3.0F, 0.0F)}) {
    float u = 0, v = 0, z = 0;
    ASSERT_TRUE(cam.project(p, u, v, z));
    const Eigen::Vector3d ray = cam.pixel_ray_world(u, v);
    const Eigen::Vector3d to_p = (p.cast<double>() - cam.position_world()).normalized();
    EXPECT_GT(ray.dot(to_p), 1.0 - 1e-8);
  }
}

TEST(Camera, WritesOpenCvCalibration) {
  const SimCamera cam(CameraIntrinsics{}, ObserverPose{});
  const std::string path = std::string(TWINSIGHT_BINARY_DIR) + "/sim_test_camera.yaml";
  cam.write_yaml(path);
  cv::FileStorage fs(path, cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat k, d;
  fs["camera_matrix"] >> k;
  fs["distortion_coefficients"] >> d;
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 1280);
  EXPECT_EQ(static_cast<int>(fs["image_height"]), 720);
  EXPECT_DOUBLE_EQ(k.at<double>(0, 0), 680.0);
  EXPECT_EQ(d.total(), 8U);
}

}  // namespace
}  // namespace twinsight::sim
