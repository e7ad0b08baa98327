#include "twinsight/dataset/sequence.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "twinsight/dataset/csv.hpp"

namespace twinsight::dataset {

std::string Sequence::frame_path(int frame) const {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", frame);
  return dir + "/frames/" + name;
}

cv::Mat Sequence::load_frame(int frame) const { return cv::imread(frame_path(frame), cv::IMREAD_COLOR); }

namespace {

/// meta.yaml's opponent_ids (absent file or key: none); throws naming the file when malformed.
std::vector<int> read_opponent_ids(const std::string& meta_path) {
  if (!std::filesystem::exists(meta_path)) return {};
  try {
    const YAML::Node meta = YAML::LoadFile(meta_path);
    if (!meta["opponent_ids"]) return {};
    return meta["opponent_ids"].as<std::vector<int>>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(meta_path + ": opponent_ids: " + e.what());
  }
}

}  // namespace

bool Sequence::is_opponent(int robot_id) const {
  return std::find(opponent_ids.begin(), opponent_ids.end(), robot_id) != opponent_ids.end();
}

Sequence load_sequence(const std::string& dir) {
  Sequence seq;
  seq.dir = dir;
  const CsvTable frames = CsvTable::load(dir + "/frames.csv");
  for (std::size_t r = 0; r < frames.rows(); ++r) {
    FrameInfo f;
    f.frame = static_cast<int>(frames.integer(r, "frame"));
    f.stamp_ns = frames.integer(r, "stamp_ns");
    f.observer_x_m = frames.number(r, "observer_x_m");
    f.observer_y_m = frames.number(r, "observer_y_m");
    f.observer_heading_rad = frames.number(r, "observer_heading_rad");
    f.cam_height_m = frames.number(r, "cam_height_m");
    f.cam_pitch_rad = frames.number(r, "cam_pitch_rad");
    f.cam_roll_rad = frames.number(r, "cam_roll_rad");
    if (f.frame != static_cast<int>(seq.frames.size())) {
      throw std::runtime_error(dir + "/frames.csv: frame " + std::to_string(f.frame) +
                               " out of order (expected " + std::to_string(seq.frames.size()) + ")");
    }
    seq.frames.push_back(f);
  }
  seq.truth.resize(seq.frames.size());
  seq.opponent_ids = read_opponent_ids(dir + "/meta.yaml");
  // A recording (docs/recording.md) has no gt.csv until it is labelled.
  const CsvTable gt = std::filesystem::exists(dir + "/gt.csv") ? CsvTable::load(dir + "/gt.csv")
                                                               : CsvTable::parse("frame\n", dir + "/gt.csv");
  for (std::size_t r = 0; r < gt.rows(); ++r) {
    RobotTruth t;
    t.frame = static_cast<int>(gt.integer(r, "frame"));
    if (t.frame < 0 || t.frame >= static_cast<int>(seq.frames.size())) {
      throw std::runtime_error(dir + "/gt.csv: data row " + std::to_string(r + 1) + ": frame " +
                               std::to_string(t.frame) + " not in frames.csv");
    }
    t.robot_id = static_cast<int>(gt.integer(r, "robot_id"));
    t.visible_fraction = gt.number(r, "visible_fraction");
    t.box = cv::Rect2f(static_cast<float>(gt.number(r, "box_x")), static_cast<float>(gt.number(r, "box_y")),
                       static_cast<float>(gt.number(r, "box_w")), static_cast<float>(gt.number(r, "box_h")));
    t.foot_px = cv::Point2f(static_cast<float>(gt.number(r, "foot_u")),
                            static_cast<float>(gt.number(r, "foot_v")));
    t.ground_xy_m = cv::Point2d(gt.number(r, "ground_x_m"), gt.number(r, "ground_y_m"));
    t.abs_heading_rad = gt.number(r, "abs_heading_rad");
    t.rel_heading_rad = gt.number(r, "rel_heading_rad");
    t.fallen = gt.integer(r, "fallen") != 0;
    seq.truth[static_cast<std::size_t>(t.frame)].push_back(t);
  }
  const std::string headings_path = dir + "/headings.csv";
  if (std::filesystem::exists(headings_path)) {
    const CsvTable h = CsvTable::load(headings_path);
    for (std::size_t r = 0; r < h.rows(); ++r) {
      HeadingRecord rec;
      rec.robot_id = static_cast<int>(h.integer(r, "robot_id"));
      rec.send_stamp_ns = h.integer(r, "send_stamp_ns");
      rec.recv_stamp_ns = h.integer(r, "recv_stamp_ns");
      rec.sender_stamp_ns = h.integer(r, "sender_stamp_ns");
      rec.heading_rad = h.number(r, "heading_rad");
      rec.lost = h.integer(r, "lost") != 0;
      seq.headings.push_back(rec);
    }
  }
  return seq;
}

}  // namespace twinsight::dataset
