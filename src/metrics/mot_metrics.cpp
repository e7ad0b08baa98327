#include "twinsight/metrics/mot_metrics.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

#include "twinsight/track/assignment.hpp"

namespace twinsight::metrics {
namespace {

using FrameIndex = std::map<int, std::vector<const MotRow*>>;

FrameIndex index_by_frame(const std::vector<MotRow>& rows) {
  FrameIndex idx;
  for (const MotRow& r : rows) idx[r.frame].push_back(&r);
  return idx;
}

std::vector<int> all_frames(const FrameIndex& a, const FrameIndex& b) {
  std::set<int> f;
  for (const auto& [k, v] : a) f.insert(k);
  for (const auto& [k, v] : b) f.insert(k);
  return {f.begin(), f.end()};
}

const std::vector<const MotRow*>& rows_at(const FrameIndex& idx, int frame) {
  static const std::vector<const MotRow*> kEmpty;
  const auto it = idx.find(frame);
  return it == idx.end() ? kEmpty : it->second;
}

/// Min-cost assignment that first maximises the number of valid pairs (like
/// py-motmetrics' lap with NaN entries). Returns row -> col or -1.
std::vector<int> assign_valid(const Eigen::MatrixXd& cost, const Eigen::MatrixXi& valid) {
  const auto n = cost.rows();
  const auto m = cost.cols();
  std::vector<int> out(n, -1);
  if (n == 0 || m == 0 || valid.sum() == 0) return out;
  double max_abs = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      if (valid(i, j) != 0) max_abs = std::max(max_abs, std::abs(cost(i, j)));
    }
  }
  const double large = 2.0 * static_cast<double>(std::min(n, m)) * (max_abs + 1.0) + 1.0;
  Eigen::MatrixXd c = cost;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      if (valid(i, j) == 0) c(i, j) = large;
    }
  }
  const std::vector<int> a = track::solve_assignment(c);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (a[i] >= 0 && valid(i, a[i]) != 0) out[i] = a[i];
  }
  return out;
}

/// CLEAR MOT and identity state carried across the frames of one sequence.
struct ClearState {
  std::map<int, int> m;                          // object id -> hypothesis id (last correspondence)
  std::map<int, int> last_match;                 // object id -> frame of its last match
  std::map<int, int> obj_count;                  // object id -> frames present
  std::map<int, int> tracked;                    // object id -> frames matched
  std::map<int, std::vector<char>> track_flags;  // per object, per present frame: matched?
  std::map<std::pair<int, int>, int> overlap;    // (oid, hid) -> frames with valid distance
  std::map<int, int> hyp_count;                  // hypothesis id -> frames present
  int last_frame = std::numeric_limits<int>::min();
};

/// Matches one frame's objects to hypotheses (dist = 1 - IoU, valid = may match):
/// last frame's still valid correspondences first, then min-cost Hungarian on the
/// rest. Counts matches, switches and the matched distance; returns object -> hypothesis.
std::vector<int> match_frame(int frame, const std::vector<const MotRow*>& objs,
                             const std::vector<const MotRow*>& hyps, const Eigen::MatrixXd& dist,
                             const Eigen::MatrixXi& valid, ClearState& st, MotCounts& c) {
  const auto n = static_cast<Eigen::Index>(objs.size());
  const auto k = static_cast<Eigen::Index>(hyps.size());
  std::vector<int> obj_match(objs.size(), -1);
  std::vector<char> hyp_used(hyps.size(), 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int oid = objs[i]->id;
    const auto it = st.m.find(oid);
    if (it == st.m.end() || st.last_match[oid] != st.last_frame) continue;
    for (Eigen::Index j = 0; j < k; ++j) {
      if (hyp_used[j] != 0 || hyps[j]->id != it->second) continue;
      if (valid(i, j) != 0) {
        obj_match[i] = static_cast<int>(j);
        hyp_used[j] = 1;
        c.sum_distance += dist(i, j);
        ++c.num_matches;
        st.last_match[oid] = frame;
      }
      break;
    }
  }
  Eigen::MatrixXi rest = valid;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < k; ++j) {
      if (obj_match[i] >= 0 || hyp_used[j] != 0) rest(i, j) = 0;
    }
  }
  const std::vector<int> a = assign_valid(dist, rest);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (a[i] < 0) continue;
    const int oid = objs[i]->id;
    const int hid = hyps[a[i]]->id;
    const auto it = st.m.find(oid);
    if (it != st.m.end() && it->second != hid) ++c.num_switches;
    st.m[oid] = hid;
    st.last_match[oid] = frame;
    obj_match[i] = a[i];
    c.sum_distance += dist(i, a[i]);
    ++c.num_matches;
  }
  return obj_match;
}

/// One frame of count_mot: distances, matching, misses and false positives.
void count_frame(int frame, const std::vector<const MotRow*>& objs,
                 const std::vector<const MotRow*>& hyps, double max_dist, ClearState& st,
                 MotCounts& c) {
  ++c.num_frames;
  c.num_objects += static_cast<int>(objs.size());
  c.num_predictions += static_cast<int>(hyps.size());
  const auto n = static_cast<Eigen::Index>(objs.size());
  const auto k = static_cast<Eigen::Index>(hyps.size());
  Eigen::MatrixXd dist(n, k);
  Eigen::MatrixXi valid = Eigen::MatrixXi::Zero(n, k);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < k; ++j) {
      dist(i, j) = 1.0 - box_iou(*objs[i], *hyps[j]);
      if (dist(i, j) <= max_dist) {
        valid(i, j) = 1;
        ++st.overlap[{objs[i]->id, hyps[j]->id}];
      }
    }
  }
  for (const MotRow* h : hyps) ++st.hyp_count[h->id];
  const std::vector<int> obj_match = match_frame(frame, objs, hyps, dist, valid, st, c);
  int matched = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const int oid = objs[i]->id;
    ++st.obj_count[oid];
    const bool ok = obj_match[i] >= 0;
    matched += ok ? 1 : 0;
    if (ok) ++st.tracked[oid];
    st.track_flags[oid].push_back(ok ? 1 : 0);
  }
  c.num_misses += static_cast<int>(n) - matched;
  c.num_false_positives += static_cast<int>(k) - matched;
  st.last_frame = frame;
}

/// GT ids, MT / PT / ML and fragmentations from the per-object tallies.
void count_coverage(ClearState& st, MtConvention convention, int last_result_frame, MotCounts& c) {
  c.num_unique_objects = static_cast<int>(st.obj_count.size());
  for (const auto& [oid, n_present] : st.obj_count) {
    switch (classify_track(st.tracked[oid], n_present, last_result_frame, convention)) {
      case TrackCoverage::kMostlyTracked:
        ++c.mostly_tracked;
        break;
      case TrackCoverage::kPartiallyTracked:
        ++c.partially_tracked;
        break;
      case TrackCoverage::kMostlyLost:
        ++c.mostly_lost;
        break;
      case TrackCoverage::kNone:
        break;
    }
    const std::vector<char>& f = st.track_flags[oid];
    const auto first = std::find(f.begin(), f.end(), 1);
    if (first == f.end()) continue;
    const auto last = std::find(f.rbegin(), f.rend(), 1).base();  // one past the last 1
    for (auto p = first + 1; p < last; ++p) {
      if (*p == 0 && *(p - 1) == 1) ++c.num_fragmentations;
    }
  }
}

/// IDTP / IDFP / IDFN: global max-overlap one-to-one matching of ids.
void count_identity(const ClearState& st, MotCounts& c) {
  std::map<int, Eigen::Index> oidx;
  std::map<int, Eigen::Index> hidx;
  for (const auto& [id, cnt] : st.obj_count)
    oidx.emplace(id, static_cast<Eigen::Index>(oidx.size()));
  for (const auto& [id, cnt] : st.hyp_count)
    hidx.emplace(id, static_cast<Eigen::Index>(hidx.size()));
  Eigen::MatrixXd gain = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(oidx.size()),
                                               static_cast<Eigen::Index>(hidx.size()));
  for (const auto& [pair, cnt] : st.overlap) gain(oidx[pair.first], hidx[pair.second]) = cnt;
  const std::vector<int> ida = track::solve_assignment(-gain);
  for (Eigen::Index i = 0; i < gain.rows(); ++i) {
    if (ida[i] >= 0) c.idtp += static_cast<int>(gain(i, ida[i]));
  }
  c.idfp = c.num_predictions - c.idtp;
  c.idfn = c.num_objects - c.idtp;
}

/// The last result frame not after the last ground-truth frame (0 when none).
int last_result_frame_in_gt(const FrameIndex& gt, const FrameIndex& result) {
  if (gt.empty()) return 0;
  const int last_gt = gt.rbegin()->first;
  int last = 0;
  for (const auto& [frame, rows] : result) {
    if (frame <= last_gt) last = frame;
  }
  return last;
}

/// One frame of HOTA: ground-truth and tracker id indices, IoU matrix.
struct FrameSim {
  std::vector<Eigen::Index> g;
  std::vector<Eigen::Index> t;
  Eigen::MatrixXd sim;
};

/// Per alpha: TP / FN / FP, AssA and LocA of r, from the frames, the global
/// alignment score and the per-id frame counts.
void score_alphas(const std::vector<FrameSim>& fs, const Eigen::MatrixXd& global,
                  const Eigen::VectorXd& gt_count, const Eigen::VectorXd& tr_count, HotaResult& r) {
  const double eps = std::numeric_limits<double>::epsilon();
  const auto ng = global.rows();
  const auto nt = global.cols();
  std::array<double, kHotaAlphas> loc{};
  std::vector<Eigen::MatrixXd> matches(kHotaAlphas, Eigen::MatrixXd::Zero(ng, nt));
  for (const FrameSim& f : fs) {
    const auto n = static_cast<Eigen::Index>(f.g.size());
    const auto k = static_cast<Eigen::Index>(f.t.size());
    if (n == 0 || k == 0) {
      for (int a = 0; a < kHotaAlphas; ++a) {
        r.fp_alpha[a] += static_cast<int>(k);
        r.fn_alpha[a] += static_cast<int>(n);
      }
      continue;
    }
    Eigen::MatrixXd score(n, k);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < k; ++j) score(i, j) = -global(f.g[i], f.t[j]) * f.sim(i, j);
    }
    const std::vector<int> asg = track::solve_assignment(score);
    for (int a = 0; a < kHotaAlphas; ++a) {
      int num = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        if (asg[i] < 0) continue;
        const double s = f.sim(i, asg[i]);
        if (s >= alpha_value(a) - eps) {
          ++num;
          loc[a] += s;
          matches[a](f.g[i], f.t[asg[i]]) += 1.0;
        }
      }
      r.tp_alpha[a] += num;
      r.fn_alpha[a] += static_cast<int>(n) - num;
      r.fp_alpha[a] += static_cast<int>(k) - num;
    }
  }
  for (int a = 0; a < kHotaAlphas; ++a) {
    double assa = 0.0;
    const Eigen::MatrixXd& mc = matches[a];
    for (Eigen::Index i = 0; i < ng; ++i) {
      for (Eigen::Index j = 0; j < nt; ++j) {
        if (mc(i, j) <= 0.0) continue;
        const double ass = mc(i, j) / std::max(1.0, gt_count(i) + tr_count(j) - mc(i, j));
        assa += mc(i, j) * ass;
      }
    }
    const double tp = r.tp_alpha[a];
    r.assa_alpha[a] = assa / std::max(1.0, tp);
    r.loca_alpha[a] = std::max(1e-10, loc[a]) / std::max(1e-10, tp);
  }
}

/// deta / hota per alpha and the four means, from the per-alpha counts, AssA and LocA.
void finish_hota(HotaResult& r) {
  r.hota = r.deta = r.assa = r.loca = 0.0;
  for (int a = 0; a < kHotaAlphas; ++a) {
    const double tp = r.tp_alpha[a];
    r.deta_alpha[a] = tp / std::max(1.0, tp + r.fn_alpha[a] + r.fp_alpha[a]);
    r.hota_alpha[a] = std::sqrt(r.deta_alpha[a] * r.assa_alpha[a]);
    r.hota += r.hota_alpha[a] / kHotaAlphas;
    r.deta += r.deta_alpha[a] / kHotaAlphas;
    r.assa += r.assa_alpha[a] / kHotaAlphas;
    r.loca += r.loca_alpha[a] / kHotaAlphas;
  }
}

}  // namespace

const char* to_string(MtConvention convention) {
  return convention == MtConvention::kDevkit ? "devkit" : "motmetrics";
}

TrackCoverage classify_track(int tracked_frames, int gt_frames, int last_result_frame,
                             MtConvention convention) {
  const double r = static_cast<double>(tracked_frames) / static_cast<double>(gt_frames);
  if (r < 0.2) return TrackCoverage::kMostlyLost;
  if (convention == MtConvention::kDevkit) {
    if (last_result_frame >= gt_frames && r <= 0.8) return TrackCoverage::kPartiallyTracked;
    return r >= 0.8 ? TrackCoverage::kMostlyTracked : TrackCoverage::kNone;
  }
  return r >= 0.8 ? TrackCoverage::kMostlyTracked : TrackCoverage::kPartiallyTracked;
}

double alpha_value(int k) { return 0.05 * (k + 1); }

double box_iou(const MotRow& a, const MotRow& b) {
  const double x1 = std::max(a.left_px, b.left_px);
  const double y1 = std::max(a.top_px, b.top_px);
  const double x2 = std::min(a.left_px + a.width_px, b.left_px + b.width_px);
  const double y2 = std::min(a.top_px + a.height_px, b.top_px + b.height_px);
  const double w = std::max(0.0, x2 - x1);
  const double h = std::max(0.0, y2 - y1);
  const double inter = w * h;
  const double uni = a.width_px * a.height_px + b.width_px * b.height_px - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

MotCounts& MotCounts::operator+=(const MotCounts& o) {
  num_frames += o.num_frames;
  num_objects += o.num_objects;
  num_predictions += o.num_predictions;
  num_unique_objects += o.num_unique_objects;
  num_matches += o.num_matches;
  num_switches += o.num_switches;
  num_false_positives += o.num_false_positives;
  num_misses += o.num_misses;
  num_fragmentations += o.num_fragmentations;
  mostly_tracked += o.mostly_tracked;
  partially_tracked += o.partially_tracked;
  mostly_lost += o.mostly_lost;
  sum_distance += o.sum_distance;
  idtp += o.idtp;
  idfp += o.idfp;
  idfn += o.idfn;
  return *this;
}

void preprocess_mot16(std::vector<MotRow>& gt, std::vector<MotRow>& result,
                      const MotEvalOptions& options) {
  const GtFormat fmt =
      options.gt_format == GtFormat::kAuto ? detect_gt_format(gt) : options.gt_format;
  if (fmt != GtFormat::kMot16) return;
  auto is_distractor = [&](const MotRow& g) {
    const int c = g.object_class;
    if (c == 2 || c == 6 || c == 7 || c == 8 || c == 12) return true;
    return c == 1 && g.visibility >= 0.0 && g.visibility < options.min_visibility;
  };
  const FrameIndex gi = index_by_frame(gt);
  std::vector<MotRow> kept_result;
  const FrameIndex ri = index_by_frame(result);
  for (const auto& [frame, hyps] : ri) {
    const auto& objs = rows_at(gi, frame);
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(objs.size()),
                         static_cast<Eigen::Index>(hyps.size()));
    Eigen::MatrixXi valid = Eigen::MatrixXi::Zero(cost.rows(), cost.cols());
    for (std::size_t i = 0; i < objs.size(); ++i) {
      for (std::size_t j = 0; j < hyps.size(); ++j) {
        const double d = 1.0 - box_iou(*objs[i], *hyps[j]);
        cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = d;
        valid(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = d <= 0.5 ? 1 : 0;
      }
    }
    const std::vector<int> a = assign_valid(cost, valid);
    std::vector<char> drop(hyps.size(), 0);
    for (std::size_t i = 0; i < objs.size(); ++i) {
      if (a[i] >= 0 && is_distractor(*objs[i])) drop[static_cast<std::size_t>(a[i])] = 1;
    }
    for (std::size_t j = 0; j < hyps.size(); ++j) {
      if (drop[j] == 0) kept_result.push_back(*hyps[j]);
    }
  }
  result = std::move(kept_result);
  std::vector<MotRow> kept_gt;
  for (const MotRow& g : gt) {
    if (g.object_class == 1 && g.conf != 0.0 && !is_distractor(g)) kept_gt.push_back(g);
  }
  gt = std::move(kept_gt);
}

MotCounts count_mot(const std::vector<MotRow>& gt, const std::vector<MotRow>& result,
                    const MotEvalOptions& options) {
  MotCounts c;
  const FrameIndex gi = index_by_frame(gt);
  const FrameIndex ri = index_by_frame(result);
  ClearState st;
  for (const int frame : all_frames(gi, ri)) {
    count_frame(frame, rows_at(gi, frame), rows_at(ri, frame), 1.0 - options.iou_threshold, st, c);
  }
  count_coverage(st, options.mt_convention, last_result_frame_in_gt(gi, ri), c);
  count_identity(st, c);
  return c;
}

MotSummary summarize(const MotCounts& c) {
  auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
  MotSummary s;
  s.counts = c;
  s.mota = 1.0 - ratio(c.num_misses + c.num_false_positives + c.num_switches, c.num_objects);
  s.motp = ratio(c.sum_distance, c.num_matches);
  s.recall = ratio(c.num_matches, c.num_objects);
  s.precision = ratio(c.num_matches, c.num_matches + c.num_false_positives);
  s.idf1 = ratio(2.0 * c.idtp, c.num_objects + c.num_predictions);
  s.idp = ratio(c.idtp, c.idtp + c.idfp);
  s.idr = ratio(c.idtp, c.idtp + c.idfn);
  return s;
}

HotaResult compute_hota(const std::vector<MotRow>& gt, const std::vector<MotRow>& result) {
  HotaResult r;
  const FrameIndex gi = index_by_frame(gt);
  const FrameIndex ri = index_by_frame(result);
  const std::vector<int> frames = all_frames(gi, ri);
  std::map<int, Eigen::Index> gid;
  std::map<int, Eigen::Index> tid;
  for (const MotRow& g : gt) gid.emplace(g.id, 0);
  for (const MotRow& t : result) tid.emplace(t.id, 0);
  {
    Eigen::Index n = 0;
    for (auto& [id, ix] : gid) ix = n++;
    n = 0;
    for (auto& [id, ix] : tid) ix = n++;
  }
  const auto ng = static_cast<Eigen::Index>(gid.size());
  const auto nt = static_cast<Eigen::Index>(tid.size());
  Eigen::MatrixXd potential = Eigen::MatrixXd::Zero(ng, nt);
  Eigen::VectorXd gt_count = Eigen::VectorXd::Zero(ng);
  Eigen::VectorXd tr_count = Eigen::VectorXd::Zero(nt);
  const double eps = std::numeric_limits<double>::epsilon();

  std::vector<FrameSim> fs;
  fs.reserve(frames.size());
  for (const int frame : frames) {
    const auto& objs = rows_at(gi, frame);
    const auto& hyps = rows_at(ri, frame);
    FrameSim f;
    for (const MotRow* o : objs) f.g.push_back(gid[o->id]);
    for (const MotRow* h : hyps) f.t.push_back(tid[h->id]);
    const auto n = static_cast<Eigen::Index>(objs.size());
    const auto k = static_cast<Eigen::Index>(hyps.size());
    f.sim.resize(n, k);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < k; ++j) f.sim(i, j) = box_iou(*objs[i], *hyps[j]);
    }
    const Eigen::VectorXd col_sum = f.sim.colwise().sum().transpose();
    const Eigen::VectorXd row_sum = f.sim.rowwise().sum();
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < k; ++j) {
        const double denom = col_sum(j) + row_sum(i) - f.sim(i, j);
        if (denom > eps) potential(f.g[i], f.t[j]) += f.sim(i, j) / denom;
      }
    }
    for (const Eigen::Index g : f.g) gt_count(g) += 1.0;
    for (const Eigen::Index t : f.t) tr_count(t) += 1.0;
    fs.push_back(std::move(f));
  }
  Eigen::MatrixXd global(ng, nt);
  for (Eigen::Index i = 0; i < ng; ++i) {
    for (Eigen::Index j = 0; j < nt; ++j) {
      global(i, j) = potential(i, j) / (gt_count(i) + tr_count(j) - potential(i, j));
    }
  }

  score_alphas(fs, global, gt_count, tr_count, r);
  finish_hota(r);
  return r;
}

HotaResult combine_hota(const std::vector<HotaResult>& sequences) {
  HotaResult r;
  std::array<double, kHotaAlphas> assa_sum{};
  std::array<double, kHotaAlphas> loca_sum{};
  for (const HotaResult& s : sequences) {
    for (int a = 0; a < kHotaAlphas; ++a) {
      r.tp_alpha[a] += s.tp_alpha[a];
      r.fn_alpha[a] += s.fn_alpha[a];
      r.fp_alpha[a] += s.fp_alpha[a];
      assa_sum[a] += s.assa_alpha[a] * s.tp_alpha[a];
      loca_sum[a] += s.loca_alpha[a] * s.tp_alpha[a];
    }
  }
  for (int a = 0; a < kHotaAlphas; ++a) {
    const double tp = r.tp_alpha[a];
    r.assa_alpha[a] = assa_sum[a] / std::max(1.0, tp);
    r.loca_alpha[a] = std::max(1e-10, loca_sum[a]) / std::max(1e-10, tp);
  }
  finish_hota(r);
  return r;
}

SequenceReport evaluate_sequence(const std::string& name, std::vector<MotRow> gt,
                                 std::vector<MotRow> result, const MotEvalOptions& options) {
  preprocess_mot16(gt, result, options);
  SequenceReport rep;
  rep.name = name;
  rep.mt_convention = options.mt_convention;
  rep.mot = summarize(count_mot(gt, result, options));
  rep.hota = compute_hota(gt, result);
  return rep;
}

SequenceReport combine_reports(const std::vector<SequenceReport>& reports) {
  SequenceReport combined;
  combined.name = "COMBINED";
  MotCounts total;
  std::vector<HotaResult> hota;
  hota.reserve(reports.size());
  for (const SequenceReport& r : reports) {
    total += r.mot.counts;
    hota.push_back(r.hota);
  }
  combined.mot = summarize(total);
  combined.hota = combine_hota(hota);
  if (!reports.empty()) combined.mt_convention = reports.front().mt_convention;
  return combined;
}

std::string format_table(const std::vector<SequenceReport>& reports, int decimals) {
  std::string out;
  char buf[512];
  std::size_t name_w = 8;  // "COMBINED"
  for (const auto& r : reports) name_w = std::max(name_w, r.name.size());
  const int w = decimals + 5;
  auto pct = [&](double v) {
    std::snprintf(buf, sizeof(buf), " %*.*f", w, decimals, 100.0 * v);
    out += buf;
  };
  auto num = [&](int v) {
    std::snprintf(buf, sizeof(buf), " %5d", v);
    out += buf;
  };
  std::snprintf(buf, sizeof(buf), "%-*s", static_cast<int>(name_w), "");
  out += buf;
  for (const char* h : {"IDF1", "IDP", "IDR", "Rcll", "Prcn"}) {
    std::snprintf(buf, sizeof(buf), " %*s", w, h);
    out += buf;
  }
  for (const char* h : {"GT", "MT", "PT", "ML", "FP", "FN", "IDs", "FM"}) {
    std::snprintf(buf, sizeof(buf), " %5s", h);
    out += buf;
  }
  for (const char* h : {"MOTA", "MOTP", "HOTA", "DetA", "AssA"}) {
    std::snprintf(buf, sizeof(buf), " %*s", w, h);
    out += buf;
  }
  out += "\n";
  auto row = [&](const std::string& name, const MotSummary& s, const HotaResult& h) {
    std::snprintf(buf, sizeof(buf), "%-*s", static_cast<int>(name_w), name.c_str());
    out += buf;
    pct(s.idf1);
    pct(s.idp);
    pct(s.idr);
    pct(s.recall);
    pct(s.precision);
    const MotCounts& c = s.counts;
    for (int v : {c.num_unique_objects, c.mostly_tracked, c.partially_tracked, c.mostly_lost,
                  c.num_false_positives, c.num_misses, c.num_switches, c.num_fragmentations}) {
      num(v);
    }
    pct(s.mota);
    pct(s.motp);
    pct(h.hota);
    pct(h.deta);
    pct(h.assa);
    out += "\n";
  };
  for (const auto& r : reports) row(r.name, r.mot, r.hota);
  if (reports.size() > 1) {
    const SequenceReport combined = combine_reports(reports);
    row(combined.name, combined.mot, combined.hota);
  }
  out += "MOTP is the mean 1 - IoU of matches (py-motmetrics); COMBINED as TrackEval.\n";
  return out;
}

}  // namespace twinsight::metrics
