#include "twinsight/eval/benchmark_report.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "twinsight/core/angle.hpp"
#include "twinsight/plot/png.hpp"
#include "twinsight/plot/xy_chart.hpp"

namespace twinsight::eval {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kFootTolerancePx = 8.0;
const double kHeadingToleranceRad = deg_to_rad(18.0);

/// Bins of a scenario trait: [edges[i], edges[i+1]), the last bin closed.
std::vector<GroupFigures> labelled_bins(const std::vector<double>& edges, const std::string& unit) {
  std::vector<GroupFigures> bins(edges.size() - 1);
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
    char label[96];
    std::snprintf(label, sizeof label, "%g-%g%s", edges[b], edges[b + 1], unit.c_str());
    bins[b].label = label;
  }
  return bins;
}

/// Scenarios binned by a trait in bins [edges[i], edges[i+1]), the last bin closed.
std::vector<GroupFigures> bin_by(const std::vector<ScenarioResult>& results,
                                 std::vector<GroupFigures> bins, const std::vector<double>& edges,
                                 const std::function<double(const ScenarioTraits&)>& trait) {
  for (const ScenarioResult& r : results) {
    const double v = trait(r.traits);
    for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
      const bool last = b + 2 == edges.size();
      if (v >= edges[b] && (v < edges[b + 1] || (last && v <= edges[b + 1]))) {
        ++bins[b].scenarios;
        accumulate(bins[b].pooled, r.table);
        break;
      }
    }
  }
  return bins;
}

std::vector<DistanceBand> distance_bands(const Table1& pooled) {
  std::vector<DistanceBand> bands;
  for (int d = 1; d < 6; ++d) bands.push_back({double(d), double(d + 1)});
  for (const RobotFrame& f : pooled.robot_frames) {
    if (!f.counted) continue;
    for (DistanceBand& b : bands) {
      if (f.distance_m < b.min_m || f.distance_m >= b.max_m) continue;
      ++b.counted;
      const bool found = f.state == RobotFrameState::kUnlabelled ||
                         f.state == RobotFrameState::kRight || f.state == RobotFrameState::kWrong;
      if (!found) break;
      ++b.detected;
      if (f.foot_status != FootStatus::kNotComputed) {
        ++b.foot_total;
        b.foot_ok += f.foot_error_px <= kFootTolerancePx ? 1 : 0;
      }
      if (!std::isnan(f.heading_error_rad)) {
        ++b.heading_total;
        b.heading_ok += f.heading_error_rad < kHeadingToleranceRad ? 1 : 0;
      }
      break;
    }
  }
  return bands;
}

/// A rate of Table 1 and the count of cases it is over.
struct RateFigure {
  const char* name;
  double (Table1::*rate)() const;
  int Table1::*cases;
};

/// The four rates of the worst-case table and the per-scenario chart, in that order.
constexpr RateFigure kRateFigures[] = {
    {"detection", &Table1::detection_rate, &Table1::eligible},
    {"foot", &Table1::foot_rate, &Table1::foot_total},
    {"heading", &Table1::heading_rate, &Table1::heading_total},
    {"identification", &Table1::id_rate, &Table1::id_frames},
};

WorstCase worst_of(const std::vector<ScenarioResult>& results, const RateFigure& f) {
  WorstCase w{f.name, "", 1.0};
  for (const ScenarioResult& r : results) {
    if (r.table.*f.cases <= 0) continue;
    const double v = (r.table.*f.rate)();
    if (w.scenario.empty() || v < w.value) w = {f.name, r.entry.name, v};
  }
  return w;
}

double pct(int num, int den) { return den > 0 ? 100.0 * num / den : 0.0; }

Json figures_json(const Table1& t) {
  return Json{{"frames", t.frames},
              {"eligible", t.eligible},
              {"detection_rate", t.detection_rate()},
              {"fp_per_1000_frames", t.fp_per_1000_frames()},
              {"foot_rate", t.foot_rate()},
              {"foot_total", t.foot_total},
              {"heading_rate", t.heading_rate()},
              {"heading_mae_deg", rad_to_deg(t.heading_mae_rad())},
              {"ground_median_rel_error", t.ground_median_rel_error()},
              {"id_rate", t.id_rate()},
              {"id_frames", t.id_frames},
              {"id_switches", t.total_id_switches()},
              {"switches_per_1000_robot_frames", switches_per_1000_robot_frames(t)},
              {"opponent_frames", t.opponent_frames},
              {"opponent_mislabel_rate", t.opponent_mislabel_rate()}};
}

/// "12.3 %" of a rate over n > 0 cases, "- (n = 0)" when there is no case.
std::string rate_text(double rate, int n) {
  if (n == 0) return "- (n = 0)";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100 * rate);
  return buf;
}

std::string figures_row(const Table1& t) {
  const std::string opponents = t.opponent_frames > 0 ? std::to_string(t.opponent_labelled_frames) +
                                                            "/" + std::to_string(t.opponent_frames)
                                                      : "-";
  char buf[512];
  std::snprintf(
      buf, sizeof buf, " | %.1f | %s | %s / %.1f deg | %.2f %% | %s (%d) | %d (%.2f) | %s",
      t.fp_per_1000_frames(), rate_text(t.foot_rate(), t.foot_total).c_str(),
      rate_text(t.heading_rate(), t.heading_total).c_str(), rad_to_deg(t.heading_mae_rad()),
      100 * t.ground_median_rel_error(), rate_text(t.id_rate(), t.id_frames).c_str(), t.id_frames,
      t.total_id_switches(), switches_per_1000_robot_frames(t), opponents.c_str());
  return rate_text(t.detection_rate(), t.eligible) + buf;
}

const char* kFiguresHeader =
    "detection | FP/1000 frames | foot <= 8 px | heading < 18 deg / MAE | ground median | "
    "identification (frames) | switches (per 1000 robot-frames) | opponents labelled";

}  // namespace

BenchmarkReport make_report(const std::vector<ScenarioResult>& results) {
  BenchmarkReport r;
  r.scenarios = results;
  std::vector<ScenarioResult> random;
  for (const ScenarioResult& s : results) {
    if (s.entry.kind == SuiteKind::kRandom) random.push_back(s);
  }
  r.random_pooled.label = "randomized, pooled";
  for (const ScenarioResult& s : random) {
    ++r.random_pooled.scenarios;
    accumulate(r.random_pooled.pooled, s.table);
  }
  for (const RateFigure& f : kRateFigures) r.worst.push_back(worst_of(random, f));
  const std::vector<double> heights{0.6, 0.9, 1.2, 1.5}, light{0.5, 0.8, 1.1, 1.4};
  r.by_camera_height = bin_by(random, labelled_bins(heights, " m"), heights,
                              [](const ScenarioTraits& t) { return t.camera_height_m; });
  r.by_light_level = bin_by(random, labelled_bins(light, ""), light,
                            [](const ScenarioTraits& t) { return t.light_level; });
  std::vector<GroupFigures> counts(3);
  counts[0].label = "1-2 robots";
  counts[1].label = "3-4 robots";
  counts[2].label = "5-6 robots";
  r.by_robot_count = bin_by(random, counts, {1, 3, 5, 6},
                            [](const ScenarioTraits& t) { return double(t.robots); });
  r.by_distance = distance_bands(r.random_pooled.pooled);
  return r;
}

namespace {

/// "evaluation" when every randomized seed lies in the evaluation range, else "development".
std::string range_name(const BenchmarkReport& r) {
  for (const ScenarioResult& s : r.scenarios) {
    if (s.entry.kind == SuiteKind::kRandom && s.entry.seed < kEvalSeedFirst) return "development";
  }
  return "evaluation";
}

}  // namespace

std::string format_report_markdown(const BenchmarkReport& r) {
  std::string md = "## Benchmark suite: " + std::to_string(r.random_pooled.scenarios) +
                   " randomized " + range_name(r) + " scenarios (pooled)\n\n| set | " +
                   kFiguresHeader + " |\n|---|---|---|---|---|---|---|---|---|\n";
  md += "| randomized, pooled | " + figures_row(r.random_pooled.pooled) + " |\n\n";
  md += "Worst randomized scenario per figure:\n\n| figure | scenario | value |\n|---|---|---|\n";
  char buf[256];
  for (const WorstCase& w : r.worst) {
    std::snprintf(buf, sizeof buf, "| %s | %s | %.1f %% |\n", w.metric.c_str(),
                  w.scenario.empty() ? "-" : w.scenario.c_str(), 100 * w.value);
    md += buf;
  }
  md += "\n## Every scenario\n\n| scenario | robots (opponents) | camera height | light | h-fov | ";
  md += std::string(kFiguresHeader) +
        " | ms/frame |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ScenarioResult& s : r.scenarios) {
    std::snprintf(buf, sizeof buf, "| %s%s | %d (%d) | %.2f m | %.2f | %.0f deg | ",
                  s.entry.name.c_str(), s.entry.kind == SuiteKind::kNamed ? " (named)" : "",
                  s.traits.robots, s.traits.opponents, s.traits.camera_height_m,
                  s.traits.light_level, s.traits.horizontal_fov_deg);
    md += buf + figures_row(s.table);
    std::snprintf(buf, sizeof buf, " | %.1f |\n", s.median_frame_ms);
    md += buf;
  }
  auto groups = [&](const std::string& title, const std::vector<GroupFigures>& g) {
    md += "\n## By " + title + " (randomized)\n\n| bin | scenarios | " + kFiguresHeader +
          " |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const GroupFigures& b : g) {
      md += "| " + b.label + " | " + std::to_string(b.scenarios) + " | " +
            (b.scenarios ? figures_row(b.pooled) : std::string("- | - | - | - | - | - | - | -")) +
            " |\n";
    }
  };
  groups("camera height", r.by_camera_height);
  groups("light level", r.by_light_level);
  groups("robot count", r.by_robot_count);
  md +=
      "\n## By distance (randomized, counted robots)\n\n| distance | robots | detection | foot <= "
      "8 "
      "px | heading < 18 deg |\n|---|---|---|---|---|\n";
  for (const DistanceBand& b : r.by_distance) {
    std::snprintf(buf, sizeof buf, "| %.0f-%.0f m | %d | %.1f %% | %.1f %% | %.1f %% |\n", b.min_m,
                  b.max_m, b.counted, pct(b.detected, b.counted), pct(b.foot_ok, b.foot_total),
                  pct(b.heading_ok, b.heading_total));
    md += buf;
  }
  return md;
}

std::string format_report_json(const BenchmarkReport& r) {
  Json j;
  j["randomized_scenarios"] = r.random_pooled.scenarios;
  j["seed_range"] = range_name(r);
  j["pooled"] = figures_json(r.random_pooled.pooled);
  for (const WorstCase& w : r.worst) {
    j["worst"][w.metric] = Json{{"scenario", w.scenario}, {"value", w.value}};
  }
  for (const ScenarioResult& s : r.scenarios) {
    Json e = figures_json(s.table);
    e["name"] = s.entry.name;
    e["kind"] = s.entry.kind == SuiteKind::kNamed ? "named" : "random";
    e["seed"] = s.entry.seed;
    e["robots"] = s.traits.robots;
    e["opponents"] = s.traits.opponents;
    e["camera_height_m"] = s.traits.camera_height_m;
    e["light_level"] = s.traits.light_level;
    e["horizontal_fov_deg"] = s.traits.horizontal_fov_deg;
    e["mota"] = s.mot.mot.mota;
    e["idf1"] = s.mot.mot.idf1;
    e["median_frame_ms"] = s.median_frame_ms;
    j["scenarios"].push_back(e);
  }
  auto groups = [&](const char* key, const std::vector<GroupFigures>& g) {
    for (const GroupFigures& b : g) {
      Json e = figures_json(b.pooled);
      e["bin"] = b.label;
      e["scenarios"] = b.scenarios;
      j["breakdowns"][key].push_back(e);
    }
  };
  groups("camera_height", r.by_camera_height);
  groups("light_level", r.by_light_level);
  groups("robot_count", r.by_robot_count);
  for (const DistanceBand& b : r.by_distance) {
    j["breakdowns"]["distance"].push_back(
        Json{{"min_m", b.min_m},
             {"max_m", b.max_m},
             {"counted", b.counted},
             {"detection_rate", pct(b.detected, b.counted) / 100},
             {"foot_rate", pct(b.foot_ok, b.foot_total) / 100},
             {"heading_rate", pct(b.heading_ok, b.heading_total) / 100}});
  }
  return j.dump(2);
}

cv::Mat render_report_png(const BenchmarkReport& r) {
  plot::XyChart per;
  per.title = "Benchmark suite: every scenario (randomized, then named)";
  per.x.label = "scenario";
  per.y.label = "rate (%)";
  per.y.min = 0.0;
  per.y.max = 100.0;
  const cv::Scalar colors[] = {{178, 114, 0}, {0, 140, 230}, {60, 160, 60}, {40, 40, 200}};
  // A rate over no case is NaN: not drawn.
  const auto rate = [](const Table1& t, const RateFigure& f) {
    return t.*f.cases > 0 ? (t.*f.rate)() : std::numeric_limits<double>::quiet_NaN();
  };
  for (int k = 0; k < 4; ++k) {
    const RateFigure& f = kRateFigures[k];
    plot::Series s{f.name, plot::SeriesKind::kLineWithDots, {}, {}, colors[k], 1, 3};
    for (std::size_t i = 0; i < r.scenarios.size(); ++i) {
      s.x.push_back(static_cast<double>(i + 1));
      s.y.push_back(100.0 * rate(r.scenarios[i].table, f));
    }
    per.series.push_back(s);
  }
  plot::RefLine ninety;
  ninety.value = 90.0;
  ninety.name = "90 %";
  per.lines = {ninety};
  plot::XyChart dist;
  dist.title = "Randomized scenarios by distance (counted robots)";
  dist.x.label = "distance (m)";
  dist.y = per.y;
  for (int k = 0; k < 3; ++k) {
    plot::Series s{kRateFigures[k].name, plot::SeriesKind::kLineWithDots, {}, {}, colors[k], 2, 3};
    for (const DistanceBand& b : r.by_distance) {
      s.x.push_back(0.5 * (b.min_m + b.max_m));
      s.y.push_back(k == 0   ? pct(b.detected, b.counted)
                    : k == 1 ? pct(b.foot_ok, b.foot_total)
                             : pct(b.heading_ok, b.heading_total));
    }
    dist.series.push_back(s);
  }
  return plot::stack_vertically({plot::render(per), plot::render(dist)});
}

}  // namespace twinsight::eval
