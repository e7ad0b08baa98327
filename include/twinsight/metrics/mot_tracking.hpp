// The tracklet layer on MOTChallenge files: MOTChallenge detection rows through
// track::track_sequence to MOTChallenge result rows, and the `tracker:` / `mot:`
// config sections (config/track_mot.yaml). Shared by `twinsight track`,
// `twinsight mot-sensitivity` and the MOT regression test. Pure; thread-compatible.
#pragma once
#include <vector>

#include "twinsight/config/schema.hpp"
#include "twinsight/metrics/mot_io.hpp"
#include "twinsight/track/sequence.hpp"
#include "twinsight/track/tracker.hpp"

namespace twinsight::metrics {

/// The two sections of a MOT tracking config file.
struct MotTrackingConfig {
  track::TrackerConfig tracker;     ///< Section `tracker:` (track::parse_tracker_config).
  track::SequenceOptions sequence;  ///< Section `mot:` (track::parse_sequence_options).
};

/// Reads the sections `tracker:` and `mot:` (both optional) of `root` and calls
/// root.finish() (any other key is an error).
MotTrackingConfig parse_mot_tracking_config(const config::Map& root);

/// Detection rows (frame, box, conf as the score) as tracker input.
std::vector<track::BoxDetection> to_box_detections(const std::vector<MotRow>& detections);

/// Tracked boxes as MOTChallenge result rows (conf = the detection score).
std::vector<MotRow> to_mot_rows(const std::vector<track::TrackedBox>& boxes);

/// to_mot_rows(track_sequence(to_box_detections(detections), tracker, sequence)).
std::vector<MotRow> track_mot(const std::vector<MotRow>& detections,
                              const track::TrackerConfig& tracker,
                              const track::SequenceOptions& sequence);

}  // namespace twinsight::metrics
