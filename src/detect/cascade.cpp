#include "twinsight/detect/cascade.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/core/persistence.hpp>

namespace twinsight::detect {

WindowHeightClamp clamp_min_window_h(double given_px, int window_h_px, double min_scale) {
  return {given_px, std::max(given_px, min_scale * window_h_px), min_scale, window_h_px};
}

std::string clamp_warning(const std::string& flag, const WindowHeightClamp& c) {
  if (!c.raised()) return {};
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s %g is below the smallest window height the model scans (%g x its %d px "
                "window): using %g px",
                flag.c_str(), c.given_px, c.min_scale, c.window_h_px, c.used_px);
  return buf;
}

namespace {
constexpr const char* kEndMarker = "twinsight-detector-end";
constexpr float kBoundSlack = 1e-3F;
}

float linear_projection(const float* weights, const float* v) {
  float acc[4] = {0.0F, 0.0F, 0.0F, 0.0F};
  for (int i = 0; i < kBlockDims; i += 4) {
    for (int k = 0; k < 4; ++k) acc[k] += weights[i + k] * v[i + k];
  }
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

ScaledModel scale_model(const CascadeModel& m, double scale, int row_stride) {
  ScaledModel sm;
  sm.scale = scale;
  sm.blocks.reserve(m.blocks.size());
  for (const Block& b : m.blocks) sm.blocks.push_back(scale_block(b, scale, row_stride));
  for (const Stage& st : m.stages) {
    std::vector<float> rest(st.weak.size(), 0.0F);
    float acc = 0.0F;
    for (std::size_t i = st.weak.size(); i-- > 0;) {
      rest[i] = acc;
      acc += std::max(st.weak[i].left, st.weak[i].right);
    }
    sm.rest_max.push_back(std::move(rest));
  }
  return sm;
}

float eval_weak(const WeakLearner& w, const std::uint32_t* origin, const ScaledBlock& sb) {
  if (w.kind == WeakKind::kStump) {
    std::uint32_t cell = 0;
    std::uint32_t total = 0;
    block_component(origin, sb, w.component, cell, total);
    // sqrt(cell / (total + eps)) <= t  <=>  cell <= t^2 (total + eps), t >= 0.
    const float t = w.threshold;
    const bool le = t >= 0.0F &&
                    static_cast<float>(cell) <= t * t * (static_cast<float>(total) + kHogEps);
    return le ? w.left : w.right;
  }
  float v[kBlockDims];
  block_feature(origin, sb, v);
  return linear_projection(w.weights.data(), v) <= w.threshold ? w.left : w.right;
}

int eval_cascade(const CascadeModel& m, const ScaledModel& sm, const std::uint32_t* origin,
                 int num_stages, float& score) {
  const int n = num_stages < 0 ? static_cast<int>(m.stages.size())
                               : std::min<int>(num_stages, static_cast<int>(m.stages.size()));
  score = 0.0F;
  for (int s = 0; s < n; ++s) {
    const Stage& st = m.stages[s];
    float sum = 0.0F;
    const float* rest = s < static_cast<int>(sm.rest_max.size()) ? sm.rest_max[s].data() : nullptr;
    const std::size_t nw = st.weak.size();
    for (std::size_t i = 0; i < nw; ++i) {
      const WeakLearner& w = st.weak[i];
      sum += eval_weak(w, origin, sm.blocks[w.block]);
      // Early rejection: even the best outputs of the remaining learners
      // cannot reach the threshold (kBoundSlack covers float rounding, so the
      // accept/reject decision equals that of the full sum).
      if (rest != nullptr && i + 1 < nw && sum + rest[i] < st.threshold - kBoundSlack) {
        score = sum + rest[i] - st.threshold;
        return s;
      }
    }
    score = sum - st.threshold;
    if (sum < st.threshold) return s;
  }
  return n;
}

Status save_cascade(const CascadeModel& m, const std::string& path) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) return Status::error(StatusCode::kIoError, path + ": cannot open for writing");
    fs << "format" << "twinsight-hog-cascade";
    fs << "format_version" << kCascadeFormatVersion;
    fs << "window_w_px" << m.window_w_px << "window_h_px" << m.window_h_px;
    fs << "box_h_px" << m.box_h_px << "box_aspect" << m.box_aspect;
    fs << "metadata" << "{";
    for (const auto& [k, v] : m.metadata) fs << k << v;
    fs << "}";
    fs << "block_count" << static_cast<int>(m.blocks.size());
    fs << "blocks" << "[:";
    for (const Block& b : m.blocks) fs << b.x << b.y << b.w << b.h;
    fs << "]";
    fs << "stage_count" << static_cast<int>(m.stages.size());
    fs << "stages" << "[";
    for (const Stage& st : m.stages) {
      fs << "{" << "threshold" << st.threshold << "weak" << "[";
      for (const WeakLearner& w : st.weak) {
        fs << "{:" << "kind" << (w.kind == WeakKind::kStump ? "stump" : "linear");
        fs << "block" << w.block;
        if (w.kind == WeakKind::kStump) fs << "component" << w.component;
        fs << "threshold" << w.threshold << "left" << w.left << "right" << w.right;
        if (w.kind == WeakKind::kLinear) {
          fs << "weights" << "[:";
          for (float x : w.weights) fs << x;
          fs << "]";
        }
        fs << "}";
      }
      fs << "]" << "}";
    }
    fs << "]";
    fs << "end" << kEndMarker;
    fs.release();
  } catch (const cv::Exception& e) {
    return Status::error(StatusCode::kIoError, path + ": write failed: " + e.what());
  }
  return Status::ok();
}

namespace {

// Each reader returns what is wrong with its part of the model file ("" when it is fine);
// cv::Exception from a malformed file passes through.

std::string read_header(const cv::FileStorage& fs, CascadeModel& m) {
  if (fs["format"].empty() || static_cast<std::string>(fs["format"]) != "twinsight-hog-cascade") {
    return "not a twinsight HOG cascade model (key 'format' missing or wrong)";
  }
  if (!fs["format_version"].isInt()) return "format_version missing";
  const int version = static_cast<int>(fs["format_version"]);
  if (version != kCascadeFormatVersion) {
    return "format_version " + std::to_string(version) + " not supported (this build reads " +
           std::to_string(kCascadeFormatVersion) + ")";
  }
  if (fs["end"].empty() || static_cast<std::string>(fs["end"]) != kEndMarker) {
    return "truncated model (end marker missing)";
  }
  m.window_w_px = static_cast<int>(fs["window_w_px"]);
  m.window_h_px = static_cast<int>(fs["window_h_px"]);
  m.box_h_px = static_cast<float>(fs["box_h_px"]);
  m.box_aspect = static_cast<float>(fs["box_aspect"]);
  if (m.window_w_px < 8 || m.window_h_px < 8 || m.window_w_px > 1024 || m.window_h_px > 1024) {
    return "window size out of range";
  }
  if (!(m.box_h_px > 0.0F) || !(m.box_aspect > 0.0F)) return "box_h_px/box_aspect invalid";
  const cv::FileNode md = fs["metadata"];
  if (md.isMap()) {
    for (const cv::FileNode& n : md) m.metadata[n.name()] = static_cast<std::string>(n);
  }
  return "";
}

std::string read_blocks(const cv::FileStorage& fs, CascadeModel& m) {
  const cv::FileNode blocks = fs["blocks"];
  const int block_count = static_cast<int>(fs["block_count"]);
  if (!blocks.isSeq() || static_cast<int>(blocks.size()) != 4 * block_count) {
    return "blocks: expected " + std::to_string(block_count) + " blocks";
  }
  for (int i = 0; i < block_count; ++i) {
    Block b{static_cast<int>(blocks[4 * i]), static_cast<int>(blocks[4 * i + 1]),
            static_cast<int>(blocks[4 * i + 2]), static_cast<int>(blocks[4 * i + 3])};
    if (b.x < 0 || b.y < 0 || b.w < 2 || b.h < 2 || b.x + b.w > m.window_w_px ||
        b.y + b.h > m.window_h_px) {
      return "block " + std::to_string(i) + " outside the window";
    }
    m.blocks.push_back(b);
  }
  return "";
}

// One weak learner of stage `where` ("stage N"), its block index below block_count.
std::string read_weak(const cv::FileNode& wn, const std::string& where, int block_count,
                      WeakLearner& w) {
  const std::string kind = static_cast<std::string>(wn["kind"]);
  if (kind == "stump") {
    w.kind = WeakKind::kStump;
  } else if (kind == "linear") {
    w.kind = WeakKind::kLinear;
  } else {
    return where + ": unknown weak kind '" + kind + "'";
  }
  w.block = static_cast<int>(wn["block"]);
  if (w.block < 0 || w.block >= block_count) return where + ": block index out of range";
  w.threshold = static_cast<float>(wn["threshold"]);
  w.left = static_cast<float>(wn["left"]);
  w.right = static_cast<float>(wn["right"]);
  if (w.kind == WeakKind::kStump) {
    w.component = static_cast<int>(wn["component"]);
    if (w.component < 0 || w.component >= kBlockDims) return where + ": component out of range";
  } else {
    const cv::FileNode wv = wn["weights"];
    if (!wv.isSeq() || wv.size() != static_cast<std::size_t>(kBlockDims)) {
      return where + ": linear learner needs 36 weights";
    }
    for (const cv::FileNode& x : wv) w.weights.push_back(static_cast<float>(x));
  }
  if (!std::isfinite(w.threshold) || !std::isfinite(w.left) || !std::isfinite(w.right)) {
    return where + ": non-finite value";
  }
  return "";
}

std::string read_stages(const cv::FileStorage& fs, CascadeModel& m) {
  const int block_count = static_cast<int>(m.blocks.size());
  const cv::FileNode stages = fs["stages"];
  const int stage_count = static_cast<int>(fs["stage_count"]);
  if (!stages.isSeq() || static_cast<int>(stages.size()) != stage_count || stage_count < 1) {
    return "stages: expected stage_count = " + std::to_string(stage_count) + " stages";
  }
  for (int s = 0; s < stage_count; ++s) {
    const std::string where = "stage " + std::to_string(s);
    const cv::FileNode sn = stages[s];
    Stage st;
    st.threshold = static_cast<float>(sn["threshold"]);
    const cv::FileNode weak = sn["weak"];
    if (!weak.isSeq() || weak.size() == 0) return where + ": no weak learners";
    for (const cv::FileNode& wn : weak) {
      WeakLearner w;
      if (std::string what = read_weak(wn, where, block_count, w); !what.empty()) return what;
      st.weak.push_back(std::move(w));
    }
    m.stages.push_back(std::move(st));
  }
  return "";
}

}  // namespace

std::variant<CascadeModel, Status> load_cascade(const std::string& path) {
  auto bad = [&](const std::string& what) {
    return Status::error(StatusCode::kInvalidInput, path + ": " + what);
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::error(StatusCode::kNotFound, path + ": detector model file not found");
  }
  CascadeModel m;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) return bad("cannot open or parse detector model");
    for (auto* read : {read_header, read_blocks, read_stages}) {
      if (std::string what = read(fs, m); !what.empty()) return bad(what);
    }
  } catch (const cv::Exception& e) {
    return bad(std::string("corrupt detector model: ") + e.what());
  }
  return m;
}

}  // namespace twinsight::detect

namespace twinsight::detect {

cv::Rect2f window_to_box(const CascadeModel& m, const cv::Rect2f& window) {
  const float s = window.height / static_cast<float>(m.window_h_px);
  const float h = m.box_h_px * s;
  const float w = h * m.box_aspect;
  const cv::Point2f c(window.x + window.width * 0.5F, window.y + window.height * 0.5F);
  return {c.x - w * 0.5F, c.y - h * 0.5F, w, h};
}

cv::Rect2f box_to_window(const CascadeModel& m, const cv::Rect2f& box) {
  const float s = box.height / m.box_h_px;
  const float w = m.window_w_px * s;
  const float h = m.window_h_px * s;
  const cv::Point2f c(box.x + box.width * 0.5F, box.y + box.height * 0.5F);
  return {c.x - w * 0.5F, c.y - h * 0.5F, w, h};
}

float box_iou(const cv::Rect2f& a, const cv::Rect2f& b) {
  const float inter = (a & b).area();
  const float uni = a.area() + b.area() - inter;
  return uni > 0.0F ? inter / uni : 0.0F;
}

}  // namespace twinsight::detect
