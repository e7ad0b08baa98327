#include "twinsight/detect/detector.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "twinsight/core/paths.hpp"
#include "twinsight/detect/scan.hpp"
#include "twinsight/detect/scan_roi.hpp"

namespace twinsight::detect {

namespace {
const config::Choices<UpscaleOctave> kUpscaleOctaves = {{"none", UpscaleOctave::kOff},
                                                        {"2x", UpscaleOctave::kOn}};
}  // namespace

const config::Section<DetectorConfig>& detector_config_schema() {
  using D = DetectorConfig;
  static const auto s =
      config::Section<D>()
          .text("model_path", &D::model_path,
                "cascade model file; \"\" = the shipped data/models/detector.yml",
                config::Restart::kRestart)
          .number("min_window_h_px", &D::min_window_h_px, 8.0, 10000.0, "pixels",
                  "smallest scanned window height")
          .number("max_window_h_px", &D::max_window_h_px, 8.0, 10000.0, "pixels",
                  "largest scanned window height, >= min_window_h_px")
          .number("scale_factor", &D::scale_factor, 1.01, 4.0, "",
                  "ratio between scanned window heights")
          .number("stride_px", &D::stride_px, 1, 64, "base-window pixels",
                  "window step of the fine scan")
          .number("coarse_stride_px", &D::coarse_stride_px, 0, 64, "pixels",
                  "coarse scan step for the first refine_stages stages (0 = off)")
          .number("refine_stages", &D::refine_stages, 1, 1000, "",
                  "stages run on the coarse grid before refining around hits")
          .number("roi_v_min_px", &D::roi_v_min_px, 0, 100000, "pixels",
                  "rows above are not scanned")
          .numbers("roi_px", &D::roi_px, 0, 0.0, 100000.0, "pixels",
                   "[x, y, w, h] rectangle to scan; [] = the whole image")
          .check([](const config::Map& m, D& c) {
            if (!c.roi_px.empty() && c.roi_px.size() != 4) m.fail("roi_px", "[x, y, w, h] or empty");
          })
          .number("nms_iou", &D::nms_iou, 0.0, 1.0, "",
                  "windows grouped / boxes suppressed above this IoU")
          .number("min_neighbors", &D::min_neighbors, 1, 1000, "",
                  "raw windows needed for a detection")
          .number("min_score", &D::min_score, -1e9, 1e9, "",
                  "detections with a lower score are dropped")
          .choice("upscale_octave", &D::upscale_octave, kUpscaleOctaves,
                  "2x: windows under 0.8 x the model's window (51.2 px) scanned on the image at "
                  "2x; unused while min_window_h_px >= 51.2")
          .check([](const config::Map& m, D& c) {
            if (c.max_window_h_px < c.min_window_h_px) {
              m.fail("max_window_h_px", "a value >= min_window_h_px");
            }
          });
  return s;
}

DetectorConfig parse_detector_config(const config::Map& m) {
  return detector_config_schema().parse(m);
}

std::string default_model_path() { return data_layout().data_dir + "/models/detector.yml"; }

std::vector<Observation> group_hits(std::vector<RawHit> hits, double nms_iou, int min_neighbors,
                                    double min_score) {
  std::sort(hits.begin(), hits.end(), [](const RawHit& a, const RawHit& b) {
    if (a.margin != b.margin) return a.margin > b.margin;
    if (a.box.y != b.box.y) return a.box.y < b.box.y;
    return a.box.x < b.box.x;
  });
  std::vector<char> used(hits.size(), 0);
  std::vector<Observation> groups;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    if (used[i]) continue;
    double x = 0, y = 0, w = 0, h = 0;
    int n = 0;
    for (std::size_t j = i; j < hits.size(); ++j) {
      if (used[j] || box_iou(hits[i].box, hits[j].box) < nms_iou) continue;
      used[j] = 1;
      x += hits[j].box.x;
      y += hits[j].box.y;
      w += hits[j].box.width;
      h += hits[j].box.height;
      ++n;
    }
    if (n < min_neighbors) continue;
    Observation o;
    o.box = cv::Rect2f(static_cast<float>(x / n), static_cast<float>(y / n), static_cast<float>(w / n),
                       static_cast<float>(h / n));
    o.score = static_cast<float>(n) + std::tanh(hits[i].margin);
    if (o.score < min_score) continue;
    groups.push_back(o);
  }
  std::sort(groups.begin(), groups.end(),
            [](const Observation& a, const Observation& b) { return a.score > b.score; });
  std::vector<Observation> out;
  for (const Observation& g : groups) {
    bool keep = true;
    for (const Observation& k : out) {
      const float inter = (g.box & k.box).area();
      const float smaller = std::min(g.box.area(), k.box.area());
      if (box_iou(g.box, k.box) > nms_iou || (smaller > 0.0F && inter > 0.7F * smaller)) {
        keep = false;
        break;
      }
    }
    if (keep) out.push_back(g);
  }
  return out;
}

Detector::Detector(CascadeModel model, DetectorConfig cfg) : model_(std::move(model)), cfg_(std::move(cfg)) {
  hog_.compute(cv::Mat(2, 2, CV_8UC1, cv::Scalar(0)));  // builds the gradient table at start-up
}

std::variant<Detector, Status> Detector::create(const DetectorConfig& cfg) {
  const std::string path = cfg.model_path.empty() ? default_model_path() : cfg.model_path;
  auto loaded = load_cascade(path);
  if (auto* st = std::get_if<Status>(&loaded)) return *st;
  return Detector(std::move(std::get<CascadeModel>(loaded)), cfg);
}

void Detector::detect(const cv::Mat& bgr, std::vector<Observation>& out) const {
  std::vector<RawHit> hits;
  detect_raw(bgr, hits);
  out = group_hits(std::move(hits), cfg_.nms_iou, cfg_.min_neighbors, cfg_.min_score);
}

void Detector::detect_raw(const cv::Mat& bgr, std::vector<RawHit>& hits) const {
  hits.clear();
  last_windows_ = 0;
  if (bgr.empty() || bgr.depth() != CV_8U || model_.stages.empty()) return;
  if (bgr.channels() != 1 && bgr.channels() != 3 && bgr.channels() != 4) return;
  const cv::Rect roi = scan_roi(cfg_, bgr.cols, bgr.rows);
  const int W = model_.window_w_px;
  const int H = model_.window_h_px;
  if (roi.width <= W || roi.height <= H) return;
  const cv::Mat view = bgr(roi);
  if (view.channels() == 3) {
    cv::cvtColor(view, grey_, cv::COLOR_BGR2GRAY);
  } else if (view.channels() == 4) {
    cv::cvtColor(view, grey_, cv::COLOR_BGRA2GRAY);
  } else {
    view.copyTo(grey_);
  }
  levels_.clear();
  levels_.push_back(grey_);
  upscaled_.release();
  bool have_hog = false;
  int hog_level = 0;
  const double max_h = std::min(cfg_.max_window_h_px, static_cast<double>(roi.height));
  for (double wh = min_window_h_clamp().used_px; wh <= max_h + 1e-9; wh *= cfg_.scale_factor) {
    int octave = 0;
    double s = 1.0;
    octave_of(wh / H, cfg_.upscale_octave, octave, s);
    const cv::Mat& level = this->level(octave);
    if (level.empty()) break;
    if (!have_hog || hog_level != octave) {
      hog_.compute(level);
      hog_level = octave;
      have_hog = true;
    }
    const ScaledModel sm = scale_model(model_, s, hog_.row_stride());
    int span_x = 0;  // window origins x in [0, span_x]
    int span_y = 0;
    window_span(model_, s, level.cols, level.rows, span_x, span_y);
    if (span_x < 0 || span_y < 0) continue;
    const float to_img = static_cast<float>(std::ldexp(1.0, octave));
    const float ww = static_cast<float>(W * s) * to_img;
    const float whh = static_cast<float>(H * s) * to_img;
    const int nstages = static_cast<int>(model_.stages.size());
    auto full = [&](int x, int y) {
      ++last_windows_;
      float margin = 0.0F;
      if (eval_cascade(model_, sm, hog_.at(x, y), -1, margin) < nstages) return;
      const cv::Rect2f win(x * to_img + roi.x, y * to_img + roi.y, ww, whh);
      hits.push_back({window_to_box(model_, win), margin});
    };
    ScanGrid grid;
    grid.step = std::max(1, static_cast<int>(std::lround(cfg_.stride_px * s)));
    grid.coarse_step = cfg_.coarse_stride_px > 0
                           ? std::max(1, static_cast<int>(std::lround(cfg_.coarse_stride_px * s)))
                           : 0;
    grid.refine_stages = cfg_.refine_stages;
    const long long coarse = scan_level(model_, sm, hog_, span_x, span_y, grid, pass_, full);
    last_windows_ += coarse;
  }
}

const cv::Mat& Detector::level(int octave) const {
  static const cv::Mat kNone;
  if (octave < 0) {
    if (upscaled_.empty()) {
      cv::resize(grey_, upscaled_, cv::Size(grey_.cols * 2, grey_.rows * 2), 0, 0, cv::INTER_LINEAR);
    }
    return upscaled_;
  }
  while (static_cast<int>(levels_.size()) <= octave) {
    const cv::Mat& prev = levels_.back();
    if (prev.cols < 2 || prev.rows < 2) return kNone;
    cv::Mat half;
    cv::resize(prev, half, cv::Size(prev.cols / 2, prev.rows / 2), 0, 0, cv::INTER_AREA);
    levels_.push_back(half);
  }
  return levels_[static_cast<std::size_t>(octave)];
}

}  // namespace twinsight::detect
