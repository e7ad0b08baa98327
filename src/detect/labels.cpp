#include "twinsight/detect/labels.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "twinsight/dataset/csv.hpp"
#include "twinsight/dataset/sequence.hpp"

namespace twinsight::detect {

namespace fs = std::filesystem;

cv::Mat LabeledImage::image() const {
  if (!bgr.empty()) return bgr;
  return cv::imread(path, cv::IMREAD_COLOR);
}

bool overlaps_ignore(const cv::Rect2f& window_box, const cv::Rect2f& ignore_box) {
  const auto centre = [](const cv::Rect2f& r) {
    return cv::Point2f(r.x + r.width * 0.5F, r.y + r.height * 0.5F);
  };
  return window_box.contains(centre(ignore_box)) || ignore_box.contains(centre(window_box));
}

namespace {
std::string resolve(const std::string& base_file, const std::string& p) {
  if (fs::path(p).is_absolute()) return p;
  return (fs::path(base_file).parent_path() / p).string();
}
}  // namespace

std::vector<LabeledImage> load_csv_labels(const std::string& csv_path) {
  const dataset::CsvTable t = dataset::CsvTable::load(csv_path);
  for (const char* col : {"image_path", "x", "y", "w", "h"}) {
    if (!t.has_column(col)) {
      throw std::runtime_error(csv_path + ": missing column '" + col +
                               "' (expected image_path,x,y,w,h[,label])");
    }
  }
  std::map<std::string, std::size_t> index;
  std::vector<LabeledImage> out;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string path = resolve(csv_path, t.text(r, "image_path"));
    auto it = index.find(path);
    if (it == index.end()) {
      it = index.emplace(path, out.size()).first;
      out.push_back({path, {}, {}});
    }
    const double w = t.number(r, "w");
    const double h = t.number(r, "h");
    if (w <= 0.0 || h <= 0.0) continue;
    LabeledBox b;
    b.box = cv::Rect2f(static_cast<float>(t.number(r, "x")), static_cast<float>(t.number(r, "y")),
                       static_cast<float>(w), static_cast<float>(h));
    if (t.has_column("label")) {
      const std::string& label = t.text(r, "label");
      if (label == "fallen") {
        b.label = BoxLabel::kFallen;
      } else if (label == "ignore") {
        b.label = BoxLabel::kIgnore;
      } else if (!label.empty() && label != "robot") {
        throw std::runtime_error(csv_path + ": row " + std::to_string(r + 2) + ": label '" + label +
                                 "', expected robot, fallen or ignore");
      }
    }
    out[it->second].robots.push_back(b);
  }
  return out;
}

std::vector<HeadingLabel> load_csv_heading_labels(const std::string& csv_path) {
  const dataset::CsvTable t = dataset::CsvTable::load(csv_path);
  for (const char* col : {"image_path", "x", "y", "w", "h", "rel_heading_rad"}) {
    if (!t.has_column(col)) {
      throw std::runtime_error(csv_path + ": missing column '" + col +
                               "' (expected image_path,x,y,w,h,label,rel_heading_rad)");
    }
  }
  std::vector<HeadingLabel> out;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (t.text(r, "rel_heading_rad").empty()) continue;
    if (t.has_column("label") && !t.text(r, "label").empty() && t.text(r, "label") != "robot") {
      continue;  // fallen and ignore boxes carry no heading label
    }
    const double w = t.number(r, "w");
    const double h = t.number(r, "h");
    if (w <= 0.0 || h <= 0.0) continue;
    HeadingLabel l;
    l.image_path = resolve(csv_path, t.text(r, "image_path"));
    l.box = cv::Rect2f(static_cast<float>(t.number(r, "x")), static_cast<float>(t.number(r, "y")),
                       static_cast<float>(w), static_cast<float>(h));
    l.rel_heading_rad = t.number(r, "rel_heading_rad");
    out.push_back(std::move(l));
  }
  return out;
}

std::vector<LabeledImage> load_torso21_labels(const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(yaml_path + ": " + e.what());
  }
  const YAML::Node images = root["images"];
  if (!images.IsMap()) throw std::runtime_error(yaml_path + ": 'images' mapping missing");
  std::vector<LabeledImage> out;
  for (const auto& kv : images) {
    const std::string name = kv.first.as<std::string>();
    LabeledImage li;
    li.path = resolve(yaml_path, name);
    const YAML::Node anns = kv.second["annotations"];
    if (anns.IsSequence()) {
      for (const YAML::Node& a : anns) {
        if (!a["type"] || a["type"].as<std::string>() != "robot") continue;
        if (a["in_image"] && !a["in_image"].as<bool>()) continue;
        const YAML::Node v = a["vector"];
        if (!v.IsSequence() || v.size() != 2 || v[0].size() != 2 || v[1].size() != 2) {
          throw std::runtime_error(yaml_path + ": images." + name +
                                   ": robot 'vector' must be [[x1,y1],[x2,y2]]");
        }
        const float x1 = v[0][0].as<float>();
        const float y1 = v[0][1].as<float>();
        const float x2 = v[1][0].as<float>();
        const float y2 = v[1][1].as<float>();
        LabeledBox b;
        b.box = cv::Rect2f(std::min(x1, x2), std::min(y1, y2), std::abs(x2 - x1), std::abs(y2 - y1));
        if (a["concealed"] && a["concealed"].as<bool>()) {  // the CSV's `ignore`
          b.visible_fraction = 0.5;
          b.label = BoxLabel::kIgnore;
        }
        li.robots.push_back(b);
      }
    }
    out.push_back(std::move(li));
  }
  return out;
}

std::vector<LabeledImage> load_sequence_labels(const std::string& seq_dir, int frame_step) {
  const dataset::Sequence seq = dataset::load_sequence(seq_dir);
  std::vector<LabeledImage> out;
  const int step = std::max(1, frame_step);
  for (std::size_t i = 0; i < seq.frames.size(); i += static_cast<std::size_t>(step)) {
    LabeledImage li;
    li.path = seq.frame_path(static_cast<int>(i));
    std::error_code ec;
    if (!fs::is_regular_file(li.path, ec)) continue;  // sequences may hold every N-th image only
    if (i < seq.truth.size()) {
      for (const dataset::RobotTruth& t : seq.truth[i]) {
        if (t.visible_fraction <= 0.0 || t.box.width <= 0.0F || t.box.height <= 0.0F) continue;
        li.robots.push_back(
            {t.box, t.visible_fraction, t.fallen ? BoxLabel::kFallen : BoxLabel::kRobot});
      }
    }
    out.push_back(std::move(li));
  }
  return out;
}

}  // namespace twinsight::detect
