#include "twinsight/detect/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <thread>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "twinsight/detect/scan.hpp"

namespace twinsight::detect {

namespace {

constexpr int kMargin = 2;     // window px of context around training crops
constexpr int kStumpBins = 64;

struct GreyImage {
  cv::Mat grey;
  std::vector<cv::Mat> levels;      // pyramid octaves (levels[0] = grey), as the runtime's
  std::vector<cv::Rect2f> upright;  // every upright robot (any visibility)
  std::vector<cv::Rect2f> fallen;
  std::vector<cv::Rect2f> ignore;  // no positive, no negative (overlaps_ignore)
};

/// A candidate negative window's box is none: it overlaps an upright robot (IoU >= 0.3) or
/// touches an ignore box (overlaps_ignore).
bool near_labelled(const GreyImage& gi, const cv::Rect2f& box) {
  for (const auto& u : gi.upright) {
    if (box_iou(box, u) >= 0.3F) return true;
  }
  for (const auto& g : gi.ignore) {
    if (overlaps_ignore(box, g)) return true;
  }
  return false;
}

struct Source {
  int image = 0;
  cv::Rect2f box;
};

template <typename T>
void shuffle(std::vector<T>& v, cv::RNG& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng.uniform(0, static_cast<int>(i)));
    std::swap(v[i - 1], v[j]);
  }
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

float weak_from_features(const WeakLearner& w, const float* x) {
  const float* v = x + static_cast<std::ptrdiff_t>(w.block) * kBlockDims;
  float val = 0.0F;
  if (w.kind == WeakKind::kStump) {
    val = v[w.component];
  } else {
    val = linear_projection(w.weights.data(), v);
  }
  return val <= w.threshold ? w.left : w.right;
}

bool passes_features(const CascadeModel& m, const float* x) {
  for (const Stage& st : m.stages) {
    float sum = 0.0F;
    for (const WeakLearner& w : st.weak) sum += weak_from_features(w, x);
    if (sum < st.threshold) return false;
  }
  return true;
}

struct Candidate {
  double gain = -1.0;
  WeakLearner weak;
  std::vector<float> out;  // f(x_i) per sample
};

// A weighted histogram over kStumpBins bins: per bin the sum of the sample
// weights (W) and of the weighted labels (Y), for the split search.
struct BinStats {
  double W[kStumpBins];
  double Y[kStumpBins];

  void clear() {
    std::fill(W, W + kStumpBins, 0.0);
    std::fill(Y, Y + kStumpBins, 0.0);
  }
  void add(int k, double w, float y) {
    W[k] += w;
    Y[k] += w * y;
  }
  // The split (bins 0..split left) with the highest gain, or -1 where none splits.
  void best_split(double& gain, int& split) const {
    double wt = 0.0;
    double yt = 0.0;
    for (int k = 0; k < kStumpBins; ++k) {
      wt += W[k];
      yt += Y[k];
    }
    gain = -1.0;
    split = -1;
    double wl = 0.0;
    double yl = 0.0;
    for (int k = 0; k + 1 < kStumpBins; ++k) {
      wl += W[k];
      yl += Y[k];
      const double wr = wt - wl;
      if (wl <= 1e-12 || wr <= 1e-12) continue;
      const double g = yl * yl / wl + (yt - yl) * (yt - yl) / wr;
      if (g > gain) {
        gain = g;
        split = k;
      }
    }
  }
  // The best split if it beats `best`: its gain set there, best.weak reset; else -1.
  int take_split(Candidate& best) const {
    double gain = 0.0;
    int split = 0;
    best_split(gain, split);
    if (split < 0 || gain <= best.gain) return -1;
    best.gain = gain;
    best.weak = WeakLearner{};
    return split;
  }
  // The weighted mean label left (bins 0..split) and right of a split.
  void left_right(int split, float& l, float& rr) const {
    double wl = 0.0, yl = 0.0, wt = 0.0, yt = 0.0;
    for (int k = 0; k < kStumpBins; ++k) {
      if (k <= split) {
        wl += W[k];
        yl += Y[k];
      }
      wt += W[k];
      yt += Y[k];
    }
    l = static_cast<float>(yl / wl);
    rr = static_cast<float>((yt - yl) / (wt - wl));
  }
};

class Trainer {
 public:
  Trainer(const std::vector<LabeledImage>& data, const TrainerConfig& cfg) : cfg_(cfg) {
    if (cfg_.window_w_px < 8 || cfg_.window_h_px < 8 || cfg_.window_w_px % 2 || cfg_.window_h_px % 2) {
      throw std::invalid_argument("train-detector: window size must be even and >= 8 px");
    }
    pool_ = make_block_pool(cfg_.window_w_px, cfg_.window_h_px);
    dims_ = static_cast<int>(pool_.size()) * kBlockDims;
    std::vector<float> aspects;
    // Images decoded once, in parallel (each thread its own slice, kept in
    // data order), each with its pyramid octaves for mining.
    std::vector<GreyImage> loaded(data.size());
    {
      const int threads = std::max(1, std::min<int>(cfg_.threads, static_cast<int>(data.size())));
      auto load_part = [&](int t) {
        for (std::size_t i = static_cast<std::size_t>(t); i < data.size();
             i += static_cast<std::size_t>(threads)) {
          cv::Mat bgr = data[i].image();
          if (bgr.empty()) continue;
          GreyImage& gi = loaded[i];
          if (bgr.channels() == 3) {
            cv::cvtColor(bgr, gi.grey, cv::COLOR_BGR2GRAY);
          } else if (bgr.channels() == 4) {
            cv::cvtColor(bgr, gi.grey, cv::COLOR_BGRA2GRAY);
          } else {
            gi.grey = bgr;
          }
          gi.levels.push_back(gi.grey);
          while (gi.levels.back().rows >= 2 * cfg_.window_h_px * kMinWindowScale &&
                 gi.levels.back().cols >= 2 * cfg_.window_w_px * kMinWindowScale) {
            const cv::Mat& prev = gi.levels.back();
            cv::Mat half;
            cv::resize(prev, half, cv::Size(prev.cols / 2, prev.rows / 2), 0, 0, cv::INTER_AREA);
            gi.levels.push_back(half);
          }
        }
      };
      std::vector<std::thread> pool;
      for (int t = 1; t < threads; ++t) pool.emplace_back(load_part, t);
      load_part(0);
      for (auto& th : pool) th.join();
    }
    for (std::size_t i = 0; i < data.size(); ++i) {
      GreyImage& gi = loaded[i];
      if (gi.grey.empty()) continue;
      for (const LabeledBox& b : data[i].robots) {
        if (b.label == BoxLabel::kFallen) {
          gi.fallen.push_back(b.box);
          continue;
        }
        if (b.label == BoxLabel::kIgnore) {
          gi.ignore.push_back(b.box);
          continue;
        }
        gi.upright.push_back(b.box);
        if (b.visible_fraction >= cfg_.min_visible_fraction && b.box.height >= cfg_.min_box_h_px) {
          sources_.push_back({static_cast<int>(images_.size()), b.box});
          aspects.push_back(b.box.width / b.box.height);
        }
      }
      images_.push_back(std::move(gi));
    }
    if (sources_.empty()) throw std::invalid_argument("train-detector: no usable positive boxes");
    if (images_.empty()) throw std::invalid_argument("train-detector: no images");
    std::nth_element(aspects.begin(), aspects.begin() + aspects.size() / 2, aspects.end());
    model_.window_w_px = cfg_.window_w_px;
    model_.window_h_px = cfg_.window_h_px;
    model_.box_h_px = cfg_.box_h_px;
    model_.box_aspect = aspects[aspects.size() / 2];
    model_.blocks = pool_;
  }

  // Crop of the window around `box` at window scale `scale` (>= 1), with kMargin
  // context, optionally augmented (rotation, mirror, occlusion cut).
  cv::Mat crop_positive(const Source& s, cv::RNG& rng, bool augment, double& scale) const {
    const GreyImage& gi = images_[s.image];
    scale = augment ? rng.uniform(kMinWindowScale, 2.0 * kMinWindowScale) : 1.0;
    double q = scale * cfg_.box_h_px / s.box.height;  // crop px per source px
    const int cw = static_cast<int>(std::lround(cfg_.window_w_px * scale)) + 2 * kMargin;
    const int ch = static_cast<int>(std::lround(cfg_.window_h_px * scale)) + 2 * kMargin;
    double angle = 0.0;
    bool mirror = false;
    if (augment) {
      angle = rng.uniform(-cfg_.max_rotation_deg, cfg_.max_rotation_deg);
      mirror = rng.uniform(0, 2) == 1;
    }
    cv::Point2d c(s.box.x + s.box.width * 0.5, s.box.y + s.box.height * 0.5);
    if (augment && cfg_.max_shift_px > 0.0) {  // the runtime grid's offsets (base-window px)
      const double px = s.box.height / cfg_.box_h_px;  // source px per base-window px
      c.x += rng.uniform(-cfg_.max_shift_px, cfg_.max_shift_px) * px;
      c.y += rng.uniform(-cfg_.max_shift_px, cfg_.max_shift_px) * px;
    }
    if (augment && cfg_.max_scale_jitter > 0.0) {  // the runtime's scale steps
      const double l = std::log1p(cfg_.max_scale_jitter);
      q *= std::exp(rng.uniform(-l, l));
    }
    cv::Mat src = gi.grey;
    double qq = q;
    if (q < 1.0) {  // shrink first (anti-aliased), then rotate at scale 1
      const double half = 0.8 * std::max(cw, ch) / q;
      cv::Rect r(static_cast<int>(c.x - half), static_cast<int>(c.y - half), static_cast<int>(2 * half),
                 static_cast<int>(2 * half));
      r &= cv::Rect(0, 0, gi.grey.cols, gi.grey.rows);
      cv::resize(gi.grey(r), src, cv::Size(std::max(1, static_cast<int>(r.width * q)),
                                           std::max(1, static_cast<int>(r.height * q))),
                 0, 0, cv::INTER_AREA);
      c = cv::Point2d((c.x - r.x) * src.cols / r.width, (c.y - r.y) * src.rows / r.height);
      qq = 1.0;
    }
    const double a = angle * CV_PI / 180.0;
    const double ca = std::cos(a) * qq;
    const double sa = std::sin(a) * qq;
    const double mx = mirror ? -1.0 : 1.0;
    cv::Matx23d M(mx * ca, mx * -sa, 0.0, sa, ca, 0.0);
    M(0, 2) = cw * 0.5 - (M(0, 0) * c.x + M(0, 1) * c.y);
    M(1, 2) = ch * 0.5 - (M(1, 0) * c.x + M(1, 1) * c.y);
    cv::Mat out;
    cv::warpAffine(src, out, cv::Mat(M), cv::Size(cw, ch), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    if (augment && rng.uniform(0.0, 1.0) < cfg_.occlusion_probability) {
      // Replace a strip at the bottom, left or right of the box with background.
      const float bh = cfg_.box_h_px * static_cast<float>(scale);
      const float bw = bh * model_.box_aspect;
      const float f = static_cast<float>(rng.uniform(0.1, cfg_.max_cut_fraction));
      const float bx0 = cw * 0.5F - bw * 0.5F;
      const float by0 = ch * 0.5F - bh * 0.5F;
      cv::Rect strip;
      switch (rng.uniform(0, 3)) {
        case 0:
          strip = cv::Rect(0, static_cast<int>(by0 + bh * (1.0F - f)), cw, ch);
          break;
        case 1:
          strip = cv::Rect(0, 0, static_cast<int>(bx0 + bw * f), ch);
          break;
        default:
          strip = cv::Rect(static_cast<int>(bx0 + bw * (1.0F - f)), 0, cw, ch);
          break;
      }
      strip &= cv::Rect(0, 0, cw, ch);
      cv::Mat bg = random_background(rng, cv::Size(cw, ch));
      if (!bg.empty() && strip.area() > 0) bg(strip).copyTo(out(strip));
    }
    return out;
  }

  // A random window-size background patch (no upright robot), resized to `size`.
  cv::Mat random_background(cv::RNG& rng, cv::Size size) const {
    for (int tries = 0; tries < 20; ++tries) {
      const GreyImage& gi = images_[rng.uniform(0, static_cast<int>(images_.size()))];
      const int hw = std::min(gi.grey.rows, rng.uniform(cfg_.window_h_px, 2 * cfg_.window_h_px + 1));
      const int ww = hw * size.width / size.height;
      if (ww >= gi.grey.cols || hw >= gi.grey.rows || ww < 4) continue;
      const cv::Rect r(rng.uniform(0, gi.grey.cols - ww), rng.uniform(0, gi.grey.rows - hw), ww, hw);
      const cv::Rect2f rf(r);
      bool clear = true;
      for (const auto& u : gi.upright) clear = clear && (u & rf).area() <= 0.0F;
      if (!clear) continue;
      cv::Mat out;
      cv::resize(gi.grey(r), out, size, 0, 0, cv::INTER_AREA);
      return out;
    }
    return {};
  }

  void features_of_crop(const cv::Mat& crop, double scale, float* out) const {
    IntegralHog ih;
    ih.compute(crop);
    const std::uint32_t* origin = ih.at(kMargin, kMargin);
    for (std::size_t b = 0; b < pool_.size(); ++b) {
      block_feature(origin, scale_block(pool_[b], scale, ih.row_stride()), out + b * kBlockDims);
    }
  }

  void build_positive_pool() {
    const int pool_n = static_cast<int>(cfg_.positives * 1.3) + 10;
    cv::RNG rng(cfg_.seed * 7919 + 1);
    std::vector<int> order(sources_.size());
    std::iota(order.begin(), order.end(), 0);
    shuffle(order, rng);
    pos_feat_.assign(static_cast<std::size_t>(pool_n) * dims_, 0.0F);
    for (int i = 0; i < pool_n; ++i) {
      const Source& s = sources_[order[i % order.size()]];
      const bool augment = i >= static_cast<int>(order.size()) || (i % 2 == 1);
      double scale = 1.0;
      const cv::Mat crop = crop_positive(s, rng, augment, scale);
      pos_crops_.push_back(crop);
      features_of_crop(crop, scale, pos_feat_.data() + static_cast<std::size_t>(i) * dims_);
    }
    pos_n_ = pool_n;
  }

  struct MineOut {
    std::vector<float> feats;
    int count = 0;
    std::int64_t scanned = 0;
  };

  // Mines `quota` windows that pass the cascade so far. Each visit scans one
  // training image the way the runtime does (docs/detector.md, "Runtime"):
  // every window height from min to max negative height in steps of
  // mining_scale_factor (random phase), per octave one integral HOG, the
  // fine grid of mining_stride_px with the coarse screen of
  // mining_coarse_stride_px / mining_refine_stages (random grid offset), each
  // window through the cascade with early rejection. Of the windows that pass,
  // are no upright robot (box IoU < 0.3) and touch no ignore box
  // (overlaps_ignore), at most per_visit are kept (reservoir sample), so one
  // image cannot fill a stage. 30 % of the visits to images holding a fallen
  // robot keep only windows centred on one.
  void mine(int stage, int thread, int quota, std::int64_t max_windows, double deadline_s,
            MineOut& out) const {
    cv::RNG rng(cfg_.seed * 1000003ULL + static_cast<std::uint64_t>(stage) * 7919ULL + thread * 104729ULL + 5);
    const int per_visit = std::max(1, quota / 25);
    MineScratch m;
    m.f.resize(dims_);
    int idle_visits = 0;
    int visit = 0;
    while (out.count < quota && out.scanned < max_windows && idle_visits < 1000) {
      if (deadline_s > 0.0 && now_s() > deadline_s) break;
      ++visit;
      const std::int64_t scanned = mine_visit(visit, per_visit, rng, m);
      out.scanned += scanned;
      if (scanned == 0) {
        ++idle_visits;
        continue;
      }
      idle_visits = 0;
      keep_picks(m, quota, out);
    }
  }

  // One kept window: scaled model sms[sm], HOG cell (x, y) of its octave.
  struct MinePick {
    int sm = 0;
    int x = 0;
    int y = 0;
  };
  // A mining thread's buffers, reused across visits.
  struct MineScratch {
    std::vector<IntegralHog> hogs;
    std::vector<int> hog_visit;  // visit that computed hogs[k]
    std::vector<std::uint8_t> pass;
    std::vector<ScaledModel> sms;
    std::vector<int> sm_octave;
    std::vector<MinePick> picks;
    std::vector<float> f;
  };
  // What one visit scans: the image, the fallen robot it keeps to (if any) and its counts.
  struct MineVisit {
    const GreyImage& gi;
    bool fallen_visit;
    cv::Rect2f target;
    int per_visit;
    std::int64_t passed = 0;
    std::int64_t scanned = 0;
  };

  // Scans one random training image at every window height; returns the windows scanned.
  std::int64_t mine_visit(int visit, int per_visit, cv::RNG& rng, MineScratch& m) const {
    const int H = cfg_.window_h_px;
    const double sf = std::max(1.01, cfg_.mining_scale_factor);
    const GreyImage& gi = images_[rng.uniform(0, static_cast<int>(images_.size()))];
    const bool fallen_visit = !gi.fallen.empty() && rng.uniform(0.0, 1.0) < 0.3;
    const cv::Rect2f target =
        fallen_visit ? gi.fallen[rng.uniform(0, static_cast<int>(gi.fallen.size()))] : cv::Rect2f();
    const double phase = std::pow(sf, rng.uniform(0.0, 1.0));
    const double max_h = std::min<double>(cfg_.max_negative_window_h_px, gi.grey.rows);
    m.sms.clear();
    m.sm_octave.clear();
    m.picks.clear();
    MineVisit v{gi, fallen_visit, target, per_visit};
    for (double wh = mining_min_window_h(cfg_).used_px * phase; wh <= max_h + 1e-9; wh *= sf) {
      int octave = 0;
      double s = 1.0;
      octave_of(wh / H, octave, s);
      if (octave >= static_cast<int>(gi.levels.size())) break;
      mine_level(visit, octave, s, rng, m, v);
    }
    return v.scanned;
  }

  // Scans pyramid level `octave` at scale s for one window height: the passing windows
  // go to the reservoir m.picks (at most v.per_visit).
  void mine_level(int visit, int octave, double s, cv::RNG& rng, MineScratch& m,
                  MineVisit& v) const {
    const int W = cfg_.window_w_px;
    const int H = cfg_.window_h_px;
    const int nstages = static_cast<int>(model_.stages.size());
    const cv::Mat& level = v.gi.levels[static_cast<std::size_t>(octave)];
    if (static_cast<int>(m.hogs.size()) <= octave) {
      m.hogs.resize(static_cast<std::size_t>(octave) + 1);
      m.hog_visit.resize(static_cast<std::size_t>(octave) + 1, 0);
    }
    IntegralHog& hog = m.hogs[static_cast<std::size_t>(octave)];
    int span_x = 0;
    int span_y = 0;
    window_span(model_, s, level.cols, level.rows, span_x, span_y);
    if (span_x < 0 || span_y < 0) return;
    if (m.hog_visit[static_cast<std::size_t>(octave)] != visit) {
      hog.compute(level);
      m.hog_visit[static_cast<std::size_t>(octave)] = visit;
    }
    m.sms.push_back(scale_model(model_, s, hog.row_stride()));
    m.sm_octave.push_back(octave);
    const ScaledModel& sm = m.sms.back();
    const int smi = static_cast<int>(m.sms.size()) - 1;
    const ScanGrid grid = mining_grid(s, rng);
    const float to_img = static_cast<float>(std::ldexp(1.0, octave));
    const float wsw = static_cast<float>(W * s) * to_img;
    const float wsh = static_cast<float>(H * s) * to_img;
    auto full = [&](int x, int y) {
      ++v.scanned;
      float score = 0.0F;
      if (eval_cascade(model_, sm, hog.at(x, y), -1, score) < nstages) return;
      const cv::Rect2f win(x * to_img, y * to_img, wsw, wsh);
      if (v.fallen_visit &&
          !v.target.contains(cv::Point2f(win.x + win.width * 0.5F, win.y + win.height * 0.5F))) {
        return;
      }
      if (near_labelled(v.gi, window_to_box(model_, win))) return;
      ++v.passed;
      if (static_cast<int>(m.picks.size()) < v.per_visit) {
        m.picks.push_back({smi, x, y});
      } else {
        const std::int64_t j = static_cast<std::int64_t>(rng.uniform(0.0, 1.0) * v.passed);
        if (j < v.per_visit) m.picks[static_cast<std::size_t>(j)] = {smi, x, y};
      }
    };
    v.scanned += scan_level(model_, sm, hog, span_x, span_y, grid, m.pass, full);
  }

  // The mining grid at scale s, its offset drawn from rng.
  ScanGrid mining_grid(double s, cv::RNG& rng) const {
    ScanGrid grid;
    grid.step = std::max(1, static_cast<int>(std::lround(cfg_.mining_stride_px * s)));
    grid.coarse_step =
        cfg_.mining_coarse_stride_px > 0
            ? std::max(1, static_cast<int>(std::lround(cfg_.mining_coarse_stride_px * s)))
            : 0;
    grid.refine_stages = cfg_.mining_refine_stages;
    const int cell = std::max(grid.step, grid.coarse_step);
    grid.offset_x = rng.uniform(0, cell);
    grid.offset_y = rng.uniform(0, cell);
    return grid;
  }

  // Appends the features of the visit's picks to `out`, up to `quota` in all.
  void keep_picks(MineScratch& m, int quota, MineOut& out) const {
    for (const MinePick& p : m.picks) {
      if (out.count >= quota) break;
      const ScaledModel& sm = m.sms[static_cast<std::size_t>(p.sm)];
      const auto octave = static_cast<std::size_t>(m.sm_octave[static_cast<std::size_t>(p.sm)]);
      const std::uint32_t* origin = m.hogs[octave].at(p.x, p.y);
      for (std::size_t b = 0; b < pool_.size(); ++b) {
        block_feature(origin, sm.blocks[b], m.f.data() + b * kBlockDims);
      }
      out.feats.insert(out.feats.end(), m.f.begin(), m.f.end());
      ++out.count;
    }
  }

  // Best weak learner among `blocks` for the current weights.
  Candidate fit(const std::vector<const float*>& rows, const std::vector<float>& y,
                const std::vector<double>& w, const std::vector<std::uint8_t>& bins,
                const std::vector<int>& blocks) const {
    const int n = static_cast<int>(rows.size());
    Candidate best;
    BinStats hist;
    std::vector<float> proj(n);
    for (int b : blocks) {
      if (cfg_.learner == WeakKind::kStump) {
        fit_stumps(y, w, bins, b, hist, best);
      } else {
        fit_linear(rows, y, w, b, proj, hist, best);
      }
    }
    if (best.gain >= 0.0) {
      best.out.resize(n);
      for (int i = 0; i < n; ++i) best.out[i] = weak_from_features(best.weak, rows[i]);
    }
    return best;
  }

  // A stump on each component of block b (its samples' bins in `bins`) that beats `best`.
  void fit_stumps(const std::vector<float>& y, const std::vector<double>& w,
                  const std::vector<std::uint8_t>& bins, int b, BinStats& hist,
                  Candidate& best) const {
    const int n = static_cast<int>(y.size());
    for (int c = 0; c < kBlockDims; ++c) {
      const int j = b * kBlockDims + c;
      hist.clear();
      for (int i = 0; i < n; ++i) {
        hist.add(bins[static_cast<std::size_t>(i) * dims_ + j], w[i], y[i]);
      }
      const int split = hist.take_split(best);
      if (split < 0) continue;
      best.weak.kind = WeakKind::kStump;
      best.weak.block = b;
      best.weak.component = c;
      best.weak.threshold = static_cast<float>(split + 1) / kStumpBins;
      hist.left_right(split, best.weak.left, best.weak.right);
    }
  }

  // A threshold on the weighted-LDA projection of block b, kept in `best` if it beats it;
  // `proj` is scratch of one value per sample.
  void fit_linear(const std::vector<const float*>& rows, const std::vector<float>& y,
                  const std::vector<double>& w, int b, std::vector<float>& proj, BinStats& hist,
                  Candidate& best) const {
    const int n = static_cast<int>(rows.size());
    Eigen::Matrix<float, kBlockDims, 1> dirf;
    if (!lda_direction(rows, y, w, b, dirf)) return;
    float pmin = std::numeric_limits<float>::max();
    float pmax = std::numeric_limits<float>::lowest();
    for (int i = 0; i < n; ++i) {
      const float p = linear_projection(dirf.data(), rows[i] + b * kBlockDims);
      proj[i] = p;
      pmin = std::min(pmin, p);
      pmax = std::max(pmax, p);
    }
    if (!(pmax > pmin)) return;
    const float scale = kStumpBins / (pmax - pmin);
    hist.clear();
    for (int i = 0; i < n; ++i) {
      const int k = std::clamp(static_cast<int>((proj[i] - pmin) * scale), 0, kStumpBins - 1);
      hist.add(k, w[i], y[i]);
    }
    const int split = hist.take_split(best);
    if (split < 0) return;
    best.weak.kind = WeakKind::kLinear;
    best.weak.block = b;
    best.weak.weights.assign(dirf.data(), dirf.data() + kBlockDims);
    best.weak.threshold = pmin + static_cast<float>(split + 1) / scale;
    hist.left_right(split, best.weak.left, best.weak.right);
  }

  // The unit direction of weighted LDA on the 36-D block b; false when it degenerates.
  static bool lda_direction(const std::vector<const float*>& rows, const std::vector<float>& y,
                            const std::vector<double>& w, int b,
                            Eigen::Matrix<float, kBlockDims, 1>& dirf) {
    const int n = static_cast<int>(rows.size());
    Eigen::Matrix<double, kBlockDims, 1> mp = Eigen::Matrix<double, kBlockDims, 1>::Zero();
    Eigen::Matrix<double, kBlockDims, 1> mn = mp;
    double wp = 0.0;
    double wn = 0.0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Map<const Eigen::Matrix<float, kBlockDims, 1>> x(rows[i] + b * kBlockDims);
      if (y[i] > 0) {
        mp += w[i] * x.cast<double>();
        wp += w[i];
      } else {
        mn += w[i] * x.cast<double>();
        wn += w[i];
      }
    }
    mp /= std::max(wp, 1e-12);
    mn /= std::max(wn, 1e-12);
    Eigen::MatrixXd Xc(n, kBlockDims);
    for (int i = 0; i < n; ++i) {
      const Eigen::Map<const Eigen::Matrix<float, kBlockDims, 1>> x(rows[i] + b * kBlockDims);
      Xc.row(i) = (std::sqrt(w[i]) * (x.cast<double>() - (y[i] > 0 ? mp : mn))).transpose();
    }
    Eigen::Matrix<double, kBlockDims, kBlockDims> S = Xc.transpose() * Xc;
    S.diagonal().array() += 1e-3 * S.trace() / kBlockDims + 1e-9;
    Eigen::Matrix<double, kBlockDims, 1> dir = S.ldlt().solve(mp - mn);
    const double norm = dir.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return false;
    dir /= norm;
    dirf = dir.cast<float>();
    return true;
  }

  // Keeps the negatives (rows after n_pos) that the finished stage accepts:
  // they passed every earlier stage too, so they start the next stage's set.
  void carry_negatives(const std::vector<const float*>& rows, int n_pos, const Stage& st) {
    std::vector<float> keep;
    int kept = 0;
    for (std::size_t i = static_cast<std::size_t>(n_pos); i < rows.size(); ++i) {
      float sum = 0.0F;
      for (const WeakLearner& wl : st.weak) sum += weak_from_features(wl, rows[i]);
      if (sum < st.threshold) continue;
      keep.insert(keep.end(), rows[i], rows[i] + dims_);
      ++kept;
    }
    carried_ = std::move(keep);
    carried_n_ = kept;
  }

  // Lowers the stage threshold to just above the negative score that must
  // still be rejected for FP <= max_fp_rate (never above the current one).
  void relax_threshold(const std::vector<float>& F, int n_pos, Stage& st) const {
    std::vector<float> fneg(F.begin() + n_pos, F.end());
    const int n_neg = static_cast<int>(fneg.size());
    const int allowed = static_cast<int>(std::floor(cfg_.max_fp_rate * n_neg + 1e-9));
    if (allowed >= n_neg) return;
    std::nth_element(fneg.begin(), fneg.begin() + allowed, fneg.end(), std::greater<>());
    const float reject = fneg[allowed];  // the (allowed+1)-th highest negative score
    const float t = reject + 1e-4F * std::max(1.0F, std::abs(reject));
    st.threshold = std::min(st.threshold, t);
  }

  // Boosts one stage on rows (positives first). Fills hit/fp of the report.
  Stage boost_stage(int stage_idx, const std::vector<const float*>& rows, int n_pos, StageReport& rep) {
    const int n = static_cast<int>(rows.size());
    const int n_neg = n - n_pos;
    std::vector<float> y(n);
    std::vector<double> w(n);
    for (int i = 0; i < n; ++i) {
      y[i] = i < n_pos ? 1.0F : -1.0F;
      w[i] = i < n_pos ? 0.5 / n_pos : 0.5 / n_neg;
    }
    const std::vector<std::uint8_t> bins =
        cfg_.learner == WeakKind::kStump ? stump_bins(rows) : std::vector<std::uint8_t>{};
    cv::RNG rng(cfg_.seed * 31337ULL + static_cast<std::uint64_t>(stage_idx) + 11);
    std::vector<float> F(n, 0.0F);
    Stage st;
    std::vector<int> all(pool_.size());
    std::iota(all.begin(), all.end(), 0);
    const int per_round = std::min<int>(static_cast<int>(pool_.size()),
        cfg_.learner == WeakKind::kStump ? 3 * cfg_.candidates_per_round : cfg_.candidates_per_round);
    std::vector<float> fpos(n_pos);
    for (int round = 0; round < cfg_.max_weak_per_stage; ++round) {
      shuffle(all, rng);
      const Candidate c = fit_parallel(rows, y, w, bins, all, per_round);
      if (c.gain < 0.0) break;
      double wsum = 0.0;
      for (int i = 0; i < n; ++i) {
        F[i] += c.out[i];
        w[i] *= std::exp(-static_cast<double>(y[i]) * c.out[i]);
        wsum += w[i];
      }
      for (double& wi : w) wi /= wsum;
      st.weak.push_back(c.weak);
      // Threshold keeping min_hit_rate of the positives.
      std::copy(F.begin(), F.begin() + n_pos, fpos.begin());
      const int keep = std::min(n_pos, static_cast<int>(std::ceil(cfg_.min_hit_rate * n_pos - 1e-9)));
      std::nth_element(fpos.begin(), fpos.begin() + (keep - 1), fpos.end(), std::greater<>());
      st.threshold = fpos[keep - 1] - 1e-6F;
      int fp = 0;
      for (int i = n_pos; i < n; ++i) fp += F[i] >= st.threshold ? 1 : 0;
      if (static_cast<double>(fp) / n_neg <= cfg_.max_fp_rate) {
        if (cfg_.stage_threshold == StageThreshold::kFpRate) relax_threshold(F, n_pos, st);
        break;
      }
    }
    measure_stage(rows, n_pos, st, rep);
    return st;
  }

  // Each feature of each row quantized to kStumpBins bins (features in [0, 1]).
  std::vector<std::uint8_t> stump_bins(const std::vector<const float*>& rows) const {
    const int n = static_cast<int>(rows.size());
    std::vector<std::uint8_t> bins(static_cast<std::size_t>(n) * dims_);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < dims_; ++j) {
        bins[static_cast<std::size_t>(i) * dims_ + j] = static_cast<std::uint8_t>(
            std::min(kStumpBins - 1, static_cast<int>(rows[i][j] * kStumpBins)));
      }
    }
    return bins;
  }

  // The best weak learner over the first `per_round` blocks of `order`, dealt round-robin
  // to cfg_.threads threads (the first thread's wins ties).
  Candidate fit_parallel(const std::vector<const float*>& rows, const std::vector<float>& y,
                         const std::vector<double>& w, const std::vector<std::uint8_t>& bins,
                         const std::vector<int>& order, int per_round) const {
    const int threads = std::max(1, cfg_.threads);
    std::vector<std::vector<int>> parts(threads);
    for (int k = 0; k < per_round; ++k) parts[k % threads].push_back(order[k]);
    std::vector<Candidate> res(threads);
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) {
      pool.emplace_back([&, t] { res[t] = fit(rows, y, w, bins, parts[t]); });
    }
    res[0] = fit(rows, y, w, bins, parts[0]);
    for (auto& th : pool) th.join();
    int bi = 0;
    for (int t = 1; t < threads; ++t) {
      if (res[t].gain > res[bi].gain) bi = t;
    }
    return std::move(res[static_cast<std::size_t>(bi)]);
  }

  // Measured rates with the stored stage (same float path as the model) into `rep`.
  static void measure_stage(const std::vector<const float*>& rows, int n_pos, const Stage& st,
                            StageReport& rep) {
    const int n = static_cast<int>(rows.size());
    int hits = 0;
    int fps = 0;
    for (int i = 0; i < n; ++i) {
      float sum = 0.0F;
      for (const WeakLearner& wl : st.weak) sum += weak_from_features(wl, rows[i]);
      const bool pass = sum >= st.threshold;
      if (i < n_pos) {
        hits += pass ? 1 : 0;
      } else {
        fps += pass ? 1 : 0;
      }
    }
    rep.weak = static_cast<int>(st.weak.size());
    rep.hit_rate = static_cast<double>(hits) / n_pos;
    rep.fp_rate = static_cast<double>(fps) / (n - n_pos);
  }

  TrainResult run(const TrainProgress& progress) {
    const double t0 = now_s();
    TrainResult result;
    result.source_positives = static_cast<int>(sources_.size());
    build_positive_pool();
    result.stop_reason = "stages done";
    const double deadline = cfg_.max_train_seconds > 0.0 ? t0 + cfg_.max_train_seconds : 0.0;
    auto over_budget = [&] { return deadline > 0.0 && now_s() > deadline; };
    const std::string budget_spent =
        "time budget spent (" + std::to_string(static_cast<int>(cfg_.max_train_seconds)) + " s)";
    for (int s = 0; s < cfg_.stages; ++s) {
      if (over_budget()) {
        result.stop_reason = budget_spent;
        break;
      }
      const double ts = now_s();
      StageReport rep;
      rep.stage = s;
      std::vector<const float*> rows = passing_positives();
      const int n_pos = static_cast<int>(rows.size());
      if (n_pos < std::max(10, cfg_.positives / 2)) {
        result.stop_reason = "too few positives pass the cascade";
        break;
      }
      const int n_carried = std::min(cfg_.negatives, carried_n_);
      for (int i = 0; i < n_carried; ++i) {
        rows.push_back(carried_.data() + static_cast<std::size_t>(i) * dims_);
      }
      const int to_mine = cfg_.negatives - n_carried;
      const double tm = now_s();
      const std::vector<MineOut> mined = mine_parallel(s, to_mine, deadline);
      rep.mining_seconds = now_s() - tm;
      std::int64_t scanned = 0;
      int n_mined = 0;
      for (const MineOut& m : mined) {
        scanned += m.scanned;
        n_mined += m.count;
        for (int i = 0; i < m.count; ++i) rows.push_back(m.feats.data() + static_cast<std::size_t>(i) * dims_);
      }
      const int n_neg = n_carried + n_mined;
      rep.scanned_windows = scanned;
      rep.carried_negatives = n_carried;
      // Acceptance of freshly scanned windows (carried ones were not rescanned).
      rep.acceptance = scanned > 0 ? static_cast<double>(n_mined) / static_cast<double>(scanned)
                                   : (to_mine == 0 ? rep.acceptance : 0.0);
      if (over_budget() && n_mined < to_mine) {
        result.stop_reason = budget_spent;
        break;
      }
      if (n_neg < std::max(10, cfg_.negatives / 2) || (to_mine > 0 && n_mined < to_mine / 2)) {
        result.stop_reason = "negative windows exhausted (cascade already rejects them)";
        break;
      }
      rep.positives = n_pos;
      rep.negatives = n_neg;
      Stage st = boost_stage(s, rows, n_pos, rep);
      if (cfg_.negative_reuse == NegativeReuse::kCarry) carry_negatives(rows, n_pos, st);
      model_.stages.push_back(std::move(st));
      rep.seconds = now_s() - ts;
      result.reports.push_back(rep);
      const double elapsed = now_s() - t0;
      const double eta = elapsed / (s + 1) * (cfg_.stages - s - 1);
      if (progress) progress(rep, cfg_.stages, eta);
    }
    result.seconds = now_s() - t0;
    result.model = finished_model(result);
    return result;
  }

  // The positives that pass the cascade so far, at most cfg_.positives.
  std::vector<const float*> passing_positives() const {
    std::vector<const float*> rows;
    for (int i = 0; i < pos_n_ && static_cast<int>(rows.size()) < cfg_.positives; ++i) {
      const float* x = pos_feat_.data() + static_cast<std::size_t>(i) * dims_;
      if (passes_features(model_, x)) rows.push_back(x);
    }
    return rows;
  }

  // Mines `to_mine` negatives for stage s on cfg_.threads threads (quota and window
  // budget split evenly; this thread is thread 0).
  std::vector<MineOut> mine_parallel(int s, int to_mine, double deadline) const {
    const int threads = std::max(1, cfg_.threads);
    std::vector<MineOut> mined(threads);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) {
      const int quota = to_mine / threads + (t < to_mine % threads ? 1 : 0);
      const std::int64_t maxw = cfg_.max_mining_windows / threads;
      if (t == 0) continue;
      pool.emplace_back([&, t, quota, maxw] { mine(s, t, quota, maxw, deadline, mined[t]); });
    }
    mine(s, 0, to_mine / threads + (0 < to_mine % threads ? 1 : 0),
         cfg_.max_mining_windows / threads, deadline, mined[0]);
    for (auto& th : pool) th.join();
    return mined;
  }

  // The trained model with only the blocks its stages use, and the training's metadata.
  CascadeModel finished_model(const TrainResult& result) const {
    std::vector<int> remap(pool_.size(), -1);
    CascadeModel m = model_;
    m.blocks.clear();
    for (Stage& st : m.stages) {
      for (WeakLearner& w : st.weak) {
        if (remap[w.block] < 0) {
          remap[w.block] = static_cast<int>(m.blocks.size());
          m.blocks.push_back(pool_[w.block]);
        }
        w.block = remap[w.block];
      }
    }
    m.metadata["seed"] = std::to_string(cfg_.seed);
    m.metadata["learner"] = cfg_.learner == WeakKind::kStump ? "stump" : "linear";
    m.metadata["boosting"] = "gentle";
    m.metadata["stages_trained"] = std::to_string(m.stages.size());
    m.metadata["positives_per_stage"] = std::to_string(cfg_.positives);
    m.metadata["negatives_per_stage"] = std::to_string(cfg_.negatives);
    m.metadata["source_positives"] = std::to_string(sources_.size());
    m.metadata["images"] = std::to_string(images_.size());
    m.metadata["block_pool"] = std::to_string(pool_.size());
    m.metadata["train_seconds"] = std::to_string(result.seconds);
    m.metadata["stop_reason"] = result.stop_reason;
    m.metadata["min_hit_rate"] = std::to_string(cfg_.min_hit_rate);
    m.metadata["max_fp_rate"] = std::to_string(cfg_.max_fp_rate);
    m.metadata["stage_threshold"] = cfg_.stage_threshold == StageThreshold::kFpRate ? "fp" : "hit";
    m.metadata["negative_reuse"] = cfg_.negative_reuse == NegativeReuse::kCarry ? "carry" : "none";
    m.metadata["max_mining_windows"] = std::to_string(cfg_.max_mining_windows);
    m.metadata["max_shift_px"] = std::to_string(cfg_.max_shift_px);
    m.metadata["max_train_seconds"] = std::to_string(cfg_.max_train_seconds);
    m.metadata["max_scale_jitter"] = std::to_string(cfg_.max_scale_jitter);
    return m;
  }

  CropSet crops() {
    CropSet cs;
    cs.box_aspect = model_.box_aspect;
    build_positive_pool();
    const cv::Rect inner(kMargin, kMargin, cfg_.window_w_px, cfg_.window_h_px);
    for (int i = 0; i < std::min<int>(pos_n_, cfg_.positives); ++i) {
      const cv::Mat& c = pos_crops_[i];
      cv::Mat out;
      cv::resize(c(cv::Rect(kMargin, kMargin, c.cols - 2 * kMargin, c.rows - 2 * kMargin)), out,
                 inner.size(), 0, 0, cv::INTER_AREA);
      cs.positives.push_back(out);
    }
    cv::RNG rng(cfg_.seed * 4099 + 3);
    const cv::Size ws(cfg_.window_w_px, cfg_.window_h_px);
    for (int tries = 0; tries < 50 * cfg_.negatives && static_cast<int>(cs.negatives.size()) < cfg_.negatives; ++tries) {
      const GreyImage& gi = images_[rng.uniform(0, static_cast<int>(images_.size()))];
      const double lo = std::log(static_cast<double>(cfg_.min_negative_window_h_px));
      const double hi = std::log(static_cast<double>(std::min(cfg_.max_negative_window_h_px, gi.grey.rows)));
      if (hi < lo) continue;
      const int hw = static_cast<int>(std::exp(rng.uniform(lo, hi)));
      const int ww = hw * cfg_.window_w_px / cfg_.window_h_px;
      if (ww >= gi.grey.cols || hw >= gi.grey.rows) continue;
      const cv::Rect r(rng.uniform(0, gi.grey.cols - ww), rng.uniform(0, gi.grey.rows - hw), ww, hw);
      if (near_labelled(gi, window_to_box(model_, cv::Rect2f(r)))) continue;
      cv::Mat out;
      cv::resize(gi.grey(r), out, ws, 0, 0, cv::INTER_AREA);
      cs.negatives.push_back(out);
    }
    return cs;
  }

 private:
  TrainerConfig cfg_;
  std::vector<Block> pool_;
  int dims_ = 0;
  std::vector<GreyImage> images_;
  std::vector<Source> sources_;
  CascadeModel model_;
  std::vector<float> pos_feat_;
  std::vector<float> carried_;  ///< Negatives carried to the next stage (kCarry).
  int carried_n_ = 0;
  std::vector<cv::Mat> pos_crops_;
  int pos_n_ = 0;
};

}  // namespace

WindowHeightClamp mining_min_window_h(const TrainerConfig& cfg) {
  return clamp_min_window_h(cfg.min_negative_window_h_px, cfg.window_h_px);
}

TrainResult train_cascade(const std::vector<LabeledImage>& data, const TrainerConfig& cfg,
                          const TrainProgress& progress) {
  Trainer t(data, cfg);
  return t.run(progress);
}

CropSet make_crops(const std::vector<LabeledImage>& data, const TrainerConfig& cfg) {
  Trainer t(data, cfg);
  return t.crops();
}

}  // namespace twinsight::detect
