#include "twinsight/detect/size_gate.hpp"

namespace twinsight::detect {

SizeGateConfig parse_size_gate_config(const config::Map& m) {
  SizeGateConfig c;
  m.read("enabled", c.enabled);
  m.read("min_height_m", c.min_height_m, 0.0, 10.0);
  m.read("max_height_m", c.max_height_m, 0.0, 10.0);
  m.read("border_px", c.border_px, 0.0, 1000.0);
  if (c.min_height_m >= c.max_height_m) m.fail("min_height_m", "less than max_height_m");
  m.finish();
  return c;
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
