#include "twinsight/replay/replay.hpp"

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <thread>

#include "twinsight/dataset/sequence.hpp"
#include "twinsight/metrics/mot_io.hpp"

namespace twinsight::replay {
namespace {

const char* state_name(track::TrackletState s) {
  switch (s) {
    case track::TrackletState::kTentative: return "tentative";
    case track::TrackletState::kConfirmed: return "confirmed";
    case track::TrackletState::kLost: return "lost";
    case track::TrackletState::kDeleted: return "deleted";
  }
  return "?";
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace

const char* to_string(HeadingSource s) {
  switch (s) {
    case HeadingSource::kNone: return "none";
    case HeadingSource::kHeadingsCsv: return "headings.csv";
    case HeadingSource::kDatagrams: return record::kDatagramLogName;
  }
  return "?";
}

ReplayResult replay_recording(const std::string& dir, pipeline::ProcessorConfig cfg,
                              const net::HeadingStoreConfig& heading_cfg,
                              const ReplayOptions& options) {
  ReplayResult r;
  dataset::Sequence seq = dataset::load_sequence(dir);
  if (record::load_datagram_headings(dir, seq, options.reassembly, &r.decode)) {
    r.headings = HeadingSource::kDatagrams;
  } else if (!seq.headings.empty()) {
    r.headings = HeadingSource::kHeadingsCsv;
  }
  for (const auto& h : seq.headings) r.headings_fed += h.lost ? 0 : 1;
  for (const auto& f : seq.truth) r.scored = r.scored || !f.empty();
  if (cfg.identifier.robot_ids.empty() && !r.scored) {
    std::set<int> ids;
    for (const auto& h : seq.headings) ids.insert(h.robot_id);
    cfg.identifier.robot_ids.assign(ids.begin(), ids.end());
  }

  std::string tracklets =
      "frame,stamp_ns,tracklet_id,state,robot_id,box_x,box_y,box_w,box_h\n";
  std::string robots =
      "frame,stamp_ns,robot_id,state,tracklet_id,ground_x_m,ground_y_m,heading_rad,confidence\n";
  std::vector<metrics::MotRow> mot;
  char buf[256];

  eval::RunOptions run;
  run.max_frames = options.max_frames;
  using Clock = std::chrono::steady_clock;
  Clock::time_point wall0{};
  TimeNs stamp0 = 0;
  bool first = true;
  if (options.speed == Speed::kRealtime) {
    run.before_frame = [&](TimeNs stamp) {
      if (first) {
        wall0 = Clock::now();
        stamp0 = stamp;
        first = false;
        return;
      }
      std::this_thread::sleep_until(wall0 + std::chrono::nanoseconds(stamp - stamp0));
    };
  }
  run.on_frame = [&](int frame, const pipeline::FrameOutput& out,
                     const pipeline::FrameProcessor& proc) {
    const auto stamp = static_cast<std::int64_t>(out.stamp_ns);
    for (const track::Tracklet& t : out.tracklets) {
      const int label = proc.identifier().robot_for_tracklet(t.id);
      std::snprintf(buf, sizeof buf, "%d,%" PRId64 ",%d,%s,%d,%.3f,%.3f,%.3f,%.3f\n", frame,
                    stamp, t.id, state_name(t.state), label, t.box.x, t.box.y, t.box.width,
                    t.box.height);
      tracklets += buf;
      if (t.state == track::TrackletState::kConfirmed) {
        metrics::MotRow m;
        m.frame = frame + 1;
        m.id = t.id;
        m.left_px = t.box.x;
        m.top_px = t.box.y;
        m.width_px = t.box.width;
        m.height_px = t.box.height;
        m.conf = 1.0;
        mot.push_back(m);
      }
    }
    for (const ident::RobotEstimate& e : out.robots) {
      std::snprintf(buf, sizeof buf, "%d,%" PRId64 ",%d,%s,%d,%.4f,%.4f,%.5f,%.4f\n", frame,
                    stamp, e.robot_id, ident::to_string(e.state), e.tracklet_id, e.ground_xy_m.x,
                    e.ground_xy_m.y, e.heading_rad, e.confidence);
      robots += buf;
    }
    ++r.frames;
  };
  r.run = eval::run_sequence(seq, cfg, heading_cfg, options.score, run);
  r.tracklets_csv = std::move(tracklets);
  r.robots_csv = std::move(robots);
  r.mot_txt = metrics::format_mot(mot);
  return r;
}

void write_replay_outputs(const ReplayResult& r, const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir + ": cannot create: " + ec.message());
  write_text(out_dir + "/tracklets.csv", r.tracklets_csv);
  write_text(out_dir + "/robots.csv", r.robots_csv);
  write_text(out_dir + "/mot.txt", r.mot_txt);
  if (r.scored) {
    write_text(out_dir + "/table1.md", eval::format_markdown(r.run.table, r.run.mot));
    write_text(out_dir + "/table1.json", eval::format_json(r.run.table, r.run.mot) + "\n");
  }
}

}  // namespace twinsight::replay
