// Procedurally drawn scenes for developing and testing the detector without
// the renderer: robot-like silhouettes (head, torso, arms, legs) with a
// shadow over textured green with field lines and off-field clutter; fallen
// robots drawn lying. Deterministic by seed. Pure; thread-compatible.
#pragma once
#include <cstdint>

#include <opencv2/core.hpp>

#include "twinsight/detect/labels.hpp"

namespace twinsight::detect {

struct SynthOptions {
  cv::Size size{320, 240};   ///< Image size, px.
  int robots = 2;            ///< Upright robots.
  int fallen = 0;            ///< Lying robots (labelled fallen).
  int min_h_px = 50;         ///< Upright robot height range, px.
  int max_h_px = 110;
};

/// One scene: image + labels (every robot drawn, fully visible).
LabeledImage make_synth_scene(std::uint64_t seed, const SynthOptions& opt);

}  // namespace twinsight::detect
