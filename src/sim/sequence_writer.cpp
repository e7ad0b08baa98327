#include "twinsight/sim/sequence_writer.hpp"

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace twinsight::sim {
namespace {

std::ofstream open_csv(const std::string& path, const char* header) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << header << '\n';
  return out;
}

}  // namespace

std::string gt_row(int frame, const SimRobotTruth& t) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%d,%d,%.4f,%d,%d,%d,%d,%.2f,%.2f,%.4f,%.4f,%.5f,%.5f,%d", frame,
                t.robot_id, t.visible_fraction, t.box.x, t.box.y, t.box.width, t.box.height,
                static_cast<double>(t.foot_px.x), static_cast<double>(t.foot_px.y), t.ground_x_m,
                t.ground_y_m, t.abs_heading_rad, t.rel_heading_rad, t.fallen ? 1 : 0);
  return buf;
}

SequenceWriter::SequenceWriter(const std::string& dir, const World& world, std::uint64_t seed,
                               const SequenceWriterOptions& options)
    : dir_(dir), options_(options) {
  std::filesystem::create_directories(dir + "/frames");
  world.camera().write_yaml(dir + "/camera.yaml");
  const Scenario& s = world.scenario();
  std::ofstream meta(dir + "/meta.yaml");
  if (!meta) throw std::runtime_error(dir + "/meta.yaml: cannot write");
  meta << "scenario: " << s.name << "\n";
  meta << "scenario_file: " << s.file << "\n";
  meta << "use: " << (s.use == ScenarioUse::kTrain ? "train" : "eval") << "\n";
  meta << "seed: " << seed << "\n";
  meta << "fps: " << s.fps << "\n";
  meta << "frames: " << world.frame_count() << "\n";
  meta << "every_frames: " << options.every_frames << "\n";
  meta << "image_width: " << world.camera().intrinsics().width_px << "\n";
  meta << "image_height: " << world.camera().intrinsics().height_px << "\n";
  meta << "robot_ids: [";
  for (std::size_t i = 0; i < s.robots.size(); ++i) meta << (i ? ", " : "") << s.robots[i].id;
  meta << "]\n";
  meta << "opponent_ids: [";
  bool first = true;
  for (const RobotConfig& r : s.robots) {
    if (r.team != RobotTeam::kOpponent) continue;
    meta << (first ? "" : ", ") << r.id;
    first = false;
  }
  meta << "]\n";
  if (!options.scenario_yaml.empty()) {
    std::ofstream yaml(dir + "/scenario.yaml");
    if (!(yaml << options.scenario_yaml)) throw std::runtime_error(dir + "/scenario.yaml: cannot write");
  }
  frames_ = open_csv(dir + "/frames.csv",
                     "frame,stamp_ns,observer_x_m,observer_y_m,observer_heading_rad,cam_height_m,"
                     "cam_pitch_rad,cam_roll_rad");
  gt_ = open_csv(dir + "/gt.csv",
                 "frame,robot_id,visible_fraction,box_x,box_y,box_w,box_h,foot_u,foot_v,"
                 "ground_x_m,ground_y_m,abs_heading_rad,rel_heading_rad,fallen");
  headings_ = open_csv(dir + "/headings.csv",
                       "robot_id,send_stamp_ns,recv_stamp_ns,sender_stamp_ns,heading_rad,lost");
}

void SequenceWriter::write(const SimFrame& f) {
  char buf[512];
  const ObserverPose& o = f.observer;
  std::snprintf(buf, sizeof buf, "%d,%" PRId64 ",%.4f,%.4f,%.6f,%.4f,%.6f,%.6f", f.index,
                static_cast<std::int64_t>(f.stamp_ns), o.x_m, o.y_m, o.heading_rad, o.cam_height_m,
                o.cam_pitch_rad, o.cam_roll_rad);
  frames_ << buf << '\n';
  for (const auto& r : f.robots) gt_ << gt_row(f.index, r) << '\n';
  for (const auto& h : f.headings) {
    std::snprintf(buf, sizeof buf, "%d,%" PRId64 ",%" PRId64 ",%" PRId64 ",%.6f,%d", h.robot_id,
                  static_cast<std::int64_t>(h.send_stamp_ns),
                  static_cast<std::int64_t>(h.recv_stamp_ns),
                  static_cast<std::int64_t>(h.sender_stamp_ns), h.heading_rad, h.lost ? 1 : 0);
    headings_ << buf << '\n';
  }
  if (options_.write_images && f.index % std::max(1, options_.every_frames) == 0) {
    std::snprintf(buf, sizeof buf, "%s/frames/%06d.png", dir_.c_str(), f.index);
    if (!cv::imwrite(buf, f.bgr, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
      throw std::runtime_error(std::string(buf) + ": cannot write");
    }
  }
}

void SequenceWriter::close() {
  frames_.close();
  gt_.close();
  headings_.close();
}

SequenceWriter::~SequenceWriter() { close(); }

}  // namespace twinsight::sim
