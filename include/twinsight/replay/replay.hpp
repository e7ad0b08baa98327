// `twinsight replay`: runs the shared per-frame chain (pipeline::FrameProcessor,
// through eval::run_sequence) over a recording (docs/recording.md): the heading
// datagrams of datagrams.jsonl are decoded by the real NimbRo reassembler and
// RobotHeading decoder and fed into the HeadingStore at their arrival times,
// the frames are processed at their time stamps, either as fast as possible or
// paced to the recorded speed. Deterministic: the same recording and config
// give byte-identical outputs (no wall-clock value enters them).
// Offline, single-threaded; throws std::runtime_error naming the file on bad
// input. Thread-compatible.
#pragma once
#include <cstdint>
#include <string>

#include "twinsight/eval/runner.hpp"
#include "twinsight/net/heading_store.hpp"
#include "twinsight/net/reassembler.hpp"
#include "twinsight/pipeline/frame_processor.hpp"
#include "twinsight/record/datagram_log.hpp"

namespace twinsight::replay {

enum class Speed : std::uint8_t {
  kMax,       ///< As fast as possible.
  kRealtime,  ///< Each frame no earlier than its recorded offset from the first frame.
};

enum class HeadingSource : std::uint8_t { kNone, kHeadingsCsv, kDatagrams };
const char* to_string(HeadingSource s);

struct ReplayOptions {
  Speed speed = Speed::kMax;
  int max_frames = -1;  ///< -1: all.
  net::ReassemblerConfig reassembly;  ///< As heading_receiver.reassembly.
  eval::ScoreOptions score;
};

struct ReplayResult {
  int frames = 0;
  HeadingSource headings = HeadingSource::kNone;
  record::DecodeCounters decode;   ///< When headings == kDatagrams.
  int headings_fed = 0;            ///< Broadcast headings available to the store.
  bool scored = false;             ///< The folder had ground truth / labels (gt.csv).
  eval::RunResult run;             ///< Table 1 + MOT (meaningful when scored).
  /// frame,stamp_ns,tracklet_id,state,robot_id,box_x,box_y,box_w,box_h (confirmed and
  /// tentative tracklets; robot_id -1 = no label).
  std::string tracklets_csv;
  /// frame,stamp_ns,robot_id,state,tracklet_id,ground_x_m,ground_y_m,heading_rad,confidence
  std::string robots_csv;
  /// MOTChallenge results of the confirmed tracklets (id = tracklet id, frames from 1).
  std::string mot_txt;
};

/// Replays the recording (or any sequence folder) in `dir`. `cfg`'s camera calibration and
/// pose come from the folder (camera.yaml, frames.csv). When cfg.identifier.robot_ids is
/// empty the team is the ground truth's robots, else the robots heard in the headings.
ReplayResult replay_recording(const std::string& dir, pipeline::ProcessorConfig cfg,
                              const net::HeadingStoreConfig& heading_cfg,
                              const ReplayOptions& options);

/// Writes tracklets.csv, robots.csv, mot.txt and (when scored) table1.md / table1.json
/// into `out_dir` (created). Throws std::runtime_error naming the file.
void write_replay_outputs(const ReplayResult& r, const std::string& out_dir);

}  // namespace twinsight::replay
