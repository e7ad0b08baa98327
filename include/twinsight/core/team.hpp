// Team colour evidence of a detection and of a tracklet. Plain data, made by the
// team component (team/marker.hpp), carried by Observation and track::Tracklet,
// read by the identifier. Thread-compatible.
#pragma once
#include <cstdint>

namespace twinsight {

/// What one detection showed in its shoulder band (the upper arms, where a RoboCup
/// team wears its colour marker).
enum class MarkerStatus : std::uint8_t {
  kNotMeasured,  ///< The team stage did not run (off, or no usable field colour).
  kMarked,       ///< Enough marker-coloured pixels: the other team's colour.
  kPlain,        ///< Too few: our team's look.
  kUnjudged,     ///< The band is cut by the image border or too small to judge.
};

/// A tracklet's team as its views tell it.
enum class TeamVerdict : std::uint8_t {
  kUnknown,   ///< Too few judged views, or no clear majority.
  kOwn,       ///< Mostly plain views: may carry a teammate's label.
  kOpponent,  ///< Mostly marked views: tracked, never given a teammate's label.
};

/// Running evidence of a tracklet: the share of marked views among its judged views
/// (a running mean over the first window_views views, an exponential one after).
struct TeamEvidence {
  int judged_views = 0;
  double marked_share = 0.0;  ///< In [0, 1].
};

}  // namespace twinsight
