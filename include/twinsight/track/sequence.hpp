// Offline driver: runs a Tracker over a whole sequence of per-frame box
// detections (e.g. a MOTChallenge det.txt) and returns the reported boxes.
// Stamps are frame / fps seconds; frames without detections still advance the
// tracker (so dropped frames are handled by dT). Pure; thread-compatible.
#pragma once
#include <cstdint>
#include <vector>

#include <opencv2/core/types.hpp>

#include "twinsight/track/tracker.hpp"

namespace twinsight::track {

struct BoxDetection {
  int frame = 0;  ///< From 1.
  cv::Rect2f box;
  float score = 0.0F;
};

struct TrackedBox {
  int frame = 0;
  int id = 0;       ///< Tracklet id + 1 (MOTChallenge ids are positive).
  cv::Rect2f box;   ///< Filtered centre, smoothed detection size.
  float score = 0.0F;
};

enum class ReportPolicy : std::uint8_t {
  kConfirmedDetected,  ///< Confirmed tracklets associated in this frame (SORT-style).
  kConfirmedAndLost,   ///< Also kLost tracklets (predicted boxes).
};

enum class BoxSource : std::uint8_t {
  kFiltered,   ///< Filtered centre with the smoothed detection size.
  kDetection,  ///< The associated detection's own box (predicted box when not detected).
};

struct SequenceOptions {
  double fps = 25.0;           ///< key fps
  cv::Size image_size{640, 480};  ///< keys image_width_px, image_height_px (C_max)
  ReportPolicy report = ReportPolicy::kConfirmedDetected;
  /// Also report a tracklet's tentative frames once it gets confirmed
  /// (offline only: the output is delayed by min_hits frames).
  bool backfill_tentative = false;  ///< key backfill_tentative
  BoxSource box = BoxSource::kFiltered;  ///< key box: filtered | detection
  // key report: confirmed_detected | confirmed_and_lost
};

/// Reads the keys above from `m` and calls m.finish().
SequenceOptions parse_sequence_options(const config::Map& m);

/// Runs a fresh Tracker(config, options.image_size) over `detections`; the
/// result is sorted by frame, then id.
std::vector<TrackedBox> track_sequence(const std::vector<BoxDetection>& detections,
                                       const TrackerConfig& config,
                                       const SequenceOptions& options = {});

}  // namespace twinsight::track
