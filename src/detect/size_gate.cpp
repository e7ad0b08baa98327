#include "twinsight/detect/size_gate.hpp"

namespace twinsight::detect {

const config::Section<SizeGateConfig>& size_gate_config_schema() {
  using G = SizeGateConfig;
  static const auto s =
      config::Section<G>()
          .flag("enabled", &G::enabled, "drop boxes too short or too tall for where they stand")
          .number("min_height_m", &G::min_height_m, 0.0, 10.0, "m",
                  "an upright robot's box reaches at least this high (the igus robot: 0.88 m)")
          .number("max_height_m", &G::max_height_m, 0.0, 10.0, "m",
                  "... and at most this, > min_height_m")
          .number("border_px", &G::border_px, 0.0, 1000.0, "px",
                  "boxes this close to the image's top or bottom edge are not judged")
          .check([](const config::Map& m, G& c) {
            if (c.min_height_m >= c.max_height_m) m.fail("min_height_m", "less than max_height_m");
          });
  return s;
}

SizeGateConfig parse_size_gate_config(const config::Map& m) {
  return size_gate_config_schema().parse(m);
}

const char* to_string(BoxSize s) {
  switch (s) {
    case BoxSize::kPlausible:
      return "plausible";
    case BoxSize::kTooShort:
      return "too_short";
    case BoxSize::kTooTall:
      return "too_tall";
    case BoxSize::kNotJudged:
      return "not_judged";
  }
  return "unknown";
}

BoxSize judge_box_size(const cv::Rect2f& box, const geometry::CameraModel& camera,
                       int image_height_px, const SizeGateConfig& cfg) {
  if (!cfg.enabled) return BoxSize::kNotJudged;
  const double top = box.y;
  const double bottom = box.y + box.height;
  if (top <= cfg.border_px || bottom >= image_height_px - cfg.border_px) {
    return BoxSize::kNotJudged;
  }
  const float u = box.x + box.width * 0.5F;
  const std::optional<double> h =
      camera.upright_height_m({u, static_cast<float>(bottom)}, {u, static_cast<float>(top)});
  if (!h) return BoxSize::kNotJudged;
  if (*h < cfg.min_height_m) return BoxSize::kTooShort;
  if (*h > cfg.max_height_m) return BoxSize::kTooTall;
  return BoxSize::kPlausible;
}

}  // namespace twinsight::detect
