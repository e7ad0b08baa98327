#include "twinsight/heading/model.hpp"

#include <cmath>
#include <filesystem>
#include <mutex>

#include <libsvm/svm.h>
#include <opencv2/core/persistence.hpp>

#include "twinsight/core/angle.hpp"

namespace twinsight::heading {
namespace {

/// libsvm's load and save switch the process locale (setlocale) around their
/// number parsing; two threads doing it at once corrupt the heap. Every load
/// and save of this process goes through this lock.
std::mutex& libsvm_locale_mutex() {
  static std::mutex mu;
  return mu;
}

svm_model* locked_svm_load(const std::string& path) {
  const std::lock_guard<std::mutex> lock(libsvm_locale_mutex());
  return svm_load_model(path.c_str());
}

int locked_svm_save(const std::string& path, const svm_model* model) {
  const std::lock_guard<std::mutex> lock(libsvm_locale_mutex());
  return svm_save_model(path.c_str(), model);
}

std::string strip_suffix(const std::string& path) {
  for (const char* ext : {".svm", ".yaml"}) {
    const std::string e = ext;
    if (path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0) {
      return path.substr(0, path.size() - e.size());
    }
  }
  return path;
}

int read_int(const cv::FileNode& root, const std::string& file, const char* key) {
  const cv::FileNode n = root[key];
  if (n.empty() || n.isNone() || !(n.isInt() || n.isReal())) {
    throw HeadingModelError(file + ": missing or non-numeric key " + key);
  }
  return static_cast<int>(n.real());
}

double read_real(const cv::FileNode& root, const std::string& file, const char* key) {
  const cv::FileNode n = root[key];
  if (n.empty() || n.isNone() || !(n.isInt() || n.isReal())) {
    throw HeadingModelError(file + ": missing or non-numeric key " + key);
  }
  return n.real();
}

std::vector<float> read_vec(const cv::FileNode& root, const std::string& file, const char* key) {
  const cv::FileNode n = root[key];
  if (n.empty() || n.isNone()) throw HeadingModelError(file + ": missing key " + key);
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception& e) {
    throw HeadingModelError(file + ": " + key + ": not a matrix");
  }
  if (m.empty()) throw HeadingModelError(file + ": " + key + ": empty");
  m.convertTo(m, CV_32F);
  m = m.reshape(1, 1);
  return std::vector<float>(m.begin<float>(), m.end<float>());
}

}  // namespace

double class_centre_rad(int k) { return wrap_angle(deg_to_rad(36.0 * k)); }

int heading_class(double rel_heading_rad) {
  double deg = rad_to_deg(rel_heading_rad);
  deg = std::fmod(deg, 360.0);
  if (deg < 0) deg += 360.0;
  return static_cast<int>(std::lround(deg / 36.0)) % kNumClasses;
}

void to_nodes(const std::vector<float>& x, std::vector<svm_node>& out) {
  out.clear();
  out.reserve(x.size() + 1);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] != 0.0F) out.push_back({static_cast<int>(i) + 1, static_cast<double>(x[i])});
  }
  out.push_back({-1, 0.0});
}

HeadingModel::HeadingModel(svm_model* model, std::shared_ptr<const std::vector<svm_node>> storage,
                           FeatureLayout layout, FeatureScaling scaling, ModelMetadata meta)
    : model_(model),
      storage_(std::move(storage)),
      layout_(layout),
      scaling_(std::move(scaling)),
      meta_(std::move(meta)) {
  check();
}

HeadingModel::HeadingModel(HeadingModel&& o) noexcept { *this = std::move(o); }

HeadingModel& HeadingModel::operator=(HeadingModel&& o) noexcept {
  if (this != &o) {
    if (model_ != nullptr) svm_free_and_destroy_model(&model_);
    model_ = o.model_;
    o.model_ = nullptr;
    storage_ = std::move(o.storage_);
    layout_ = o.layout_;
    scaling_ = std::move(o.scaling_);
    meta_ = std::move(o.meta_);
    label_to_slot_ = o.label_to_slot_;
  }
  return *this;
}

HeadingModel::~HeadingModel() {
  if (model_ != nullptr) svm_free_and_destroy_model(&model_);
}

void HeadingModel::check() {
  const std::string what = "heading model";
  layout_.validate();
  const int n = layout_.feature_length();
  if (static_cast<int>(scaling_.min.size()) != n || static_cast<int>(scaling_.max.size()) != n) {
    throw HeadingModelError(what + ": scaling has " + std::to_string(scaling_.min.size()) +
                            " features, layout needs " + std::to_string(n));
  }
  if (model_ == nullptr) throw HeadingModelError(what + ": no SVM");
  if (svm_get_svm_type(model_) != C_SVC) throw HeadingModelError(what + ": not a C-SVC model");
  if (svm_check_probability_model(model_) == 0) {
    throw HeadingModelError(what + ": SVM has no probability outputs (train with -b 1)");
  }
  const int nr = svm_get_nr_class(model_);
  if (nr < 2 || nr > kNumClasses) {
    throw HeadingModelError(what + ": SVM has " + std::to_string(nr) + " classes, expected 2.." +
                            std::to_string(kNumClasses));
  }
  std::array<int, kNumClasses> labels{};
  svm_get_labels(model_, labels.data());
  label_to_slot_.fill(-1);
  for (int s = 0; s < nr; ++s) {
    if (labels[s] < 0 || labels[s] >= kNumClasses) {
      throw HeadingModelError(what + ": label " + std::to_string(labels[s]) + " outside 0..9");
    }
    label_to_slot_[labels[s]] = s;
  }
  // Largest feature index used by any support vector.
  int max_index = 0;
  const int nsv = svm_get_nr_sv(model_);
  for (int i = 0; i < nsv; ++i) {
    for (const svm_node* p = model_->SV[i]; p->index != -1; ++p) max_index = std::max(max_index, p->index);
  }
  if (max_index > n) {
    throw HeadingModelError(what + ": support vectors use feature " + std::to_string(max_index) +
                            ", layout has only " + std::to_string(n));
  }
}

HeadingModel HeadingModel::load(const std::string& path) {
  const std::string prefix = strip_suffix(path);
  const std::string yaml = prefix + ".yaml", svm = prefix + ".svm";
  if (!std::filesystem::exists(yaml)) throw HeadingModelError(yaml + ": heading model file missing");
  if (!std::filesystem::exists(svm)) throw HeadingModelError(svm + ": heading model file missing");
  HeadingModel m;
  cv::FileStorage fs;
  try {
    if (!fs.open(yaml, cv::FileStorage::READ)) throw HeadingModelError(yaml + ": cannot open");
  } catch (const cv::Exception& e) {
    throw HeadingModelError(yaml + ": cannot parse (" + e.what() + ")");
  }
  const cv::FileNode root = fs.root();
  const int version = read_int(root, yaml, "format_version");
  if (version < 1 || version > kModelFormatVersion) {
    throw HeadingModelError(yaml + ": format_version " + std::to_string(version) +
                            ", this build reads 1.." + std::to_string(kModelFormatVersion));
  }
  const cv::FileNode l = root["layout"];
  if (l.empty() || !l.isMap()) throw HeadingModelError(yaml + ": missing map 'layout'");
  m.layout_.window_px = read_int(l, yaml, "window_px");
  m.layout_.cell_px = read_int(l, yaml, "cell_px");
  m.layout_.block_px = read_int(l, yaml, "block_px");
  m.layout_.block_stride_px = read_int(l, yaml, "block_stride_px");
  m.layout_.nbins = read_int(l, yaml, "nbins");
  m.layout_.crop_top_fraction = read_real(l, yaml, "crop_top_fraction");
  // Version 1 files predate layout ids: they are all the paper's layout.
  if (version >= 2) {
    const cv::FileNode id = l["id"];
    if (id.empty() || !id.isString()) throw HeadingModelError(yaml + ": layout: missing string 'id'");
    const std::string name = static_cast<std::string>(id);
    if (!parse_layout_kind(name, m.layout_.kind)) {
      throw HeadingModelError(yaml + ": layout: unknown id '" + name +
                              "' (expected paper or body_cells)");
    }
    if (m.layout_.kind == LayoutKind::kBodyCells) {
      m.layout_.body_cols = read_int(l, yaml, "body_cols");
      m.layout_.body_rows = read_int(l, yaml, "body_rows");
      m.layout_.hue_hog = read_int(l, yaml, "hue_hog") != 0;
    }
  }
  try {
    m.layout_.validate();
  } catch (const std::invalid_argument& e) {
    throw HeadingModelError(yaml + ": layout: " + e.what());
  }
  const int stored_len = read_int(root, yaml, "feature_length");
  if (stored_len != m.layout_.feature_length()) {
    throw HeadingModelError(yaml + ": feature_length " + std::to_string(stored_len) +
                            " does not match the layout (" +
                            std::to_string(m.layout_.feature_length()) + ")");
  }
  m.scaling_.min = read_vec(root, yaml, "scale_min");
  m.scaling_.max = read_vec(root, yaml, "scale_max");
  const int classes = read_int(root, yaml, "num_classes");
  if (classes != kNumClasses) {
    throw HeadingModelError(yaml + ": num_classes " + std::to_string(classes) + ", expected 10");
  }
  const cv::FileNode md = root["metadata"];
  if (md.isMap()) {
    m.meta_.c = static_cast<double>(md["C"]);
    m.meta_.gamma = static_cast<double>(md["gamma"]);
    m.meta_.cv_accuracy = static_cast<double>(md["cv_accuracy"]);
    m.meta_.folds = static_cast<int>(md["folds"]);
    m.meta_.samples = static_cast<int>(md["samples"]);
    m.meta_.seed = static_cast<int>(md["seed"]);
    m.meta_.trained_from = static_cast<std::string>(md["trained_from"]);
  }
  m.model_ = locked_svm_load(svm);
  if (m.model_ == nullptr) throw HeadingModelError(svm + ": not a valid libsvm model");
  try {
    m.check();
  } catch (const HeadingModelError& e) {
    throw HeadingModelError(prefix + ".{svm,yaml}: " + e.what());
  }
  return m;
}

void HeadingModel::save(const std::string& prefix) const {
  const std::string yaml = prefix + ".yaml", svm = prefix + ".svm";
  if (locked_svm_save(svm, model_) != 0) throw HeadingModelError(svm + ": cannot write");
  cv::FileStorage fs(yaml, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw HeadingModelError(yaml + ": cannot write");
  fs.writeComment("twinsight heading model; the SVM is in the .svm file beside this one.");
  fs << "format_version" << kModelFormatVersion;
  fs << "layout" << "{";
  fs << "id" << layout_kind_name(layout_.kind);
  fs << "window_px" << layout_.window_px << "cell_px" << layout_.cell_px;
  fs << "block_px" << layout_.block_px << "block_stride_px" << layout_.block_stride_px;
  fs << "nbins" << layout_.nbins << "crop_top_fraction" << layout_.crop_top_fraction;
  if (layout_.kind == LayoutKind::kBodyCells) {
    fs << "body_cols" << layout_.body_cols << "body_rows" << layout_.body_rows;
    fs << "hue_hog" << (layout_.hue_hog ? 1 : 0);
    fs << "channels"
       << (layout_.hue_hog ? "grey_hog,hue_hog,body_cells(grey,accent,dark),box_centre_u,box_centre_v"
                           : "grey_hog,body_cells(grey,accent,dark),box_centre_u,box_centre_v");
  } else {
    fs << "channels" << "grey_hog,hue_hog,box_centre_u,box_centre_v";
  }
  fs << "}";
  fs << "feature_length" << layout_.feature_length();
  fs << "num_classes" << kNumClasses << "class_width_deg" << 36.0;
  fs << "class_centres" << "class k centred on k*36 deg of rho (rho = pi faces the camera)";
  fs << "scale_min" << cv::Mat(scaling_.min).reshape(1, 1);
  fs << "scale_max" << cv::Mat(scaling_.max).reshape(1, 1);
  fs << "metadata" << "{";
  fs << "C" << meta_.c << "gamma" << meta_.gamma << "cv_accuracy" << meta_.cv_accuracy;
  fs << "folds" << meta_.folds << "samples" << meta_.samples << "seed" << meta_.seed;
  fs << "trained_from" << meta_.trained_from;
  fs << "}";
}

bool HeadingModel::predict(const std::vector<float>& raw, HeadingPrediction& out) const {
  if (static_cast<int>(raw.size()) != layout_.feature_length() || model_ == nullptr) return false;
  std::vector<float> x = raw;
  scaling_.apply(x);
  thread_local std::vector<svm_node> nodes;
  to_nodes(x, nodes);
  std::array<double, kNumClasses> slots{};
  svm_predict_probability(model_, nodes.data(), slots.data());
  out.probability.fill(0.0);
  double sx = 0.0, sy = 0.0, best = -1.0;
  for (int k = 0; k < kNumClasses; ++k) {
    const int s = label_to_slot_[k];
    if (s < 0) continue;
    const double p = slots[s];
    out.probability[k] = p;
    if (p > best) {
      best = p;
      out.best_class = k;
    }
    sx += p * std::cos(class_centre_rad(k));
    sy += p * std::sin(class_centre_rad(k));
  }
  out.confidence = std::clamp(std::hypot(sx, sy), 0.0, 1.0);
  out.rel_heading_rad =
      out.confidence > 1e-9 ? wrap_angle(std::atan2(sy, sx)) : class_centre_rad(out.best_class);
  return true;
}

int HeadingModel::predict_class_scaled(const std::vector<float>& scaled) const {
  thread_local std::vector<svm_node> nodes;
  to_nodes(scaled, nodes);
  return static_cast<int>(std::lround(svm_predict(model_, nodes.data())));
}

}  // namespace twinsight::heading
