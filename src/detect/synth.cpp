#include "twinsight/detect/synth.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace twinsight::detect {

namespace {

struct Part {
  cv::Point2f c;   // centre in robot frame (units of robot height, y down from top)
  cv::Size2f s;    // size
  float angle_deg;
  bool joint;      // dark part
};

// Draws a robot of height h whose feet centre is at `foot`, rotated by
// `tilt_deg` about the foot point. Returns the bounding box of what was drawn.
cv::Rect2f draw_robot(cv::Mat& img, cv::RNG& rng, cv::Point2f foot, float h, float tilt_deg,
                      bool shadow) {
  const cv::Scalar body = rng.uniform(0, 3) == 0 ? cv::Scalar(60, 60, 60)
                                                 : cv::Scalar(225 + rng.uniform(0, 30), 225 + rng.uniform(0, 30), 220 + rng.uniform(0, 30));
  const cv::Scalar dark(25 + rng.uniform(0, 20), 25, 30);
  const float leg_swing = static_cast<float>(rng.uniform(-12.0, 12.0));
  const float arm_swing = static_cast<float>(rng.uniform(-15.0, 15.0));
  const float width_f = static_cast<float>(rng.uniform(0.85, 1.15));  // seen from the side or front
  std::vector<Part> parts = {
      {{-0.08F * width_f, 0.78F}, {0.11F, 0.42F}, leg_swing, false},
      {{0.08F * width_f, 0.78F}, {0.11F, 0.42F}, -leg_swing, false},
      {{0.0F, 0.42F}, {0.30F * width_f, 0.32F}, 0.0F, false},
      {{-0.2F * width_f, 0.45F}, {0.08F, 0.33F}, arm_swing + 8.0F, false},
      {{0.2F * width_f, 0.45F}, {0.08F, 0.33F}, -arm_swing - 8.0F, false},
      {{0.0F, 0.58F}, {0.26F * width_f, 0.06F}, 0.0F, true},
      {{0.0F, 0.97F}, {0.34F * width_f, 0.05F}, 0.0F, true},
      {{0.0F, 0.17F}, {0.12F, 0.06F}, 0.0F, true},
  };
  const float t = tilt_deg * static_cast<float>(CV_PI) / 180.0F;
  const float ct = std::cos(t);
  const float st = std::sin(t);
  auto to_img = [&](cv::Point2f p) {  // robot frame: x right, y down from the head top
    const float x = p.x * h;
    const float y = (p.y - 1.0F) * h;  // foot at y=0
    return cv::Point2f(foot.x + ct * x - st * y, foot.y + st * x + ct * y);
  };
  if (shadow) {
    cv::Mat overlay = img.clone();
    const cv::Point2f sc = to_img({0.03F, 1.0F});
    cv::ellipse(overlay, sc, cv::Size(static_cast<int>(0.32F * h), std::max(2, static_cast<int>(0.06F * h))), 0, 0, 360,
                cv::Scalar(20, 50, 20), cv::FILLED, cv::LINE_AA);
    cv::addWeighted(overlay, 0.6, img, 0.4, 0, img);
  }
  std::vector<cv::Point2f> all;
  for (const Part& p : parts) {
    const cv::RotatedRect rr(to_img(p.c), cv::Size2f(p.s.width * h, p.s.height * h),
                             p.angle_deg + tilt_deg);
    cv::Point2f pts[4];
    rr.points(pts);
    std::vector<cv::Point> poly;
    for (const auto& q : pts) {
      poly.emplace_back(cvRound(q.x), cvRound(q.y));
      all.push_back(q);
    }
    cv::fillConvexPoly(img, poly, p.joint ? dark : body, cv::LINE_AA);
  }
  const cv::Point2f head = to_img({0.0F, 0.1F});
  const int r = std::max(2, static_cast<int>(0.09F * h));
  cv::circle(img, head, r, body, cv::FILLED, cv::LINE_AA);
  cv::circle(img, to_img({0.03F, 0.09F}), std::max(1, r / 3), dark, cv::FILLED, cv::LINE_AA);
  all.emplace_back(head.x - r, head.y - r);
  all.emplace_back(head.x + r, head.y + r);
  cv::Rect2f box = cv::boundingRect(all);
  return box & cv::Rect2f(0, 0, static_cast<float>(img.cols), static_cast<float>(img.rows));
}

// Field: green with stripes below the horizon row.
void draw_field(cv::Mat& img, cv::RNG& rng, int horizon) {
  const cv::Scalar green(40 + rng.uniform(0, 20), 120 + rng.uniform(0, 40), 40 + rng.uniform(0, 20));
  img.setTo(green);
  for (int y = horizon; y < img.rows; y += 40) {
    if ((y / 40) % 2 == 0) {
      cv::rectangle(img, cv::Rect(0, y, img.cols, 20), green * 0.9, cv::FILLED);
    }
  }
}

// Off-field clutter above the horizon.
void draw_clutter(cv::Mat& img, cv::RNG& rng, int horizon) {
  cv::rectangle(img, cv::Rect(0, 0, img.cols, horizon), cv::Scalar(150, 150, 140), cv::FILLED);
  for (int i = 0; i < 12; ++i) {
    const cv::Point p(rng.uniform(0, img.cols), rng.uniform(0, std::max(1, horizon)));
    const cv::Scalar c(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255));
    if (rng.uniform(0, 2) == 0) {
      cv::rectangle(img, p, p + cv::Point(rng.uniform(5, 60), rng.uniform(5, 60)), c, cv::FILLED);
    } else {
      cv::circle(img, p, rng.uniform(3, 25), c, cv::FILLED);
    }
  }
}

// Field lines, maybe a circle arc and a ball below the horizon.
void draw_lines_and_ball(cv::Mat& img, cv::RNG& rng, int horizon) {
  for (int i = 0; i < 3; ++i) {
    const cv::Point a(rng.uniform(-img.cols, 2 * img.cols), rng.uniform(horizon, img.rows));
    const cv::Point b(rng.uniform(-img.cols, 2 * img.cols), rng.uniform(horizon, img.rows));
    cv::line(img, a, b, cv::Scalar(235, 235, 235), rng.uniform(2, 5), cv::LINE_AA);
  }
  if (rng.uniform(0, 2) == 0) {
    cv::ellipse(img, cv::Point(rng.uniform(0, img.cols), rng.uniform(horizon, img.rows)),
                cv::Size(rng.uniform(40, 200), rng.uniform(15, 60)), 0, 0, 360,
                cv::Scalar(235, 235, 235), 3, cv::LINE_AA);
  }
  // Ball.
  if (rng.uniform(0, 2) == 0) {
    const cv::Point p(rng.uniform(0, img.cols), rng.uniform(horizon, img.rows));
    cv::circle(img, p, rng.uniform(4, 12), cv::Scalar(240, 240, 240), cv::FILLED, cv::LINE_AA);
    cv::circle(img, p, 2, cv::Scalar(20, 20, 20), cv::FILLED);
  }
}

// Robots, far to near (painter's order), upright then fallen; their boxes go to `out`.
void draw_robots(cv::Mat& img, cv::RNG& rng, int horizon, const SynthOptions& opt,
                 LabeledImage& out) {
  struct Item {
    float foot_y;
    bool fallen;
  };
  std::vector<Item> items;
  for (int i = 0; i < opt.robots; ++i) items.push_back({0.0F, false});
  for (int i = 0; i < opt.fallen; ++i) items.push_back({0.0F, true});
  for (auto& it : items) {
    it.foot_y = static_cast<float>(rng.uniform(horizon + 0.3 * (img.rows - horizon), img.rows - 2.0));
  }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.foot_y < b.foot_y; });
  std::vector<cv::Rect2f> placed;
  for (const Item& it : items) {
    // Height grows with foot row (perspective).
    const float frac = (it.foot_y - horizon) / static_cast<float>(img.rows - horizon);
    float h = static_cast<float>(opt.min_h_px + (opt.max_h_px - opt.min_h_px) * frac);
    h *= static_cast<float>(rng.uniform(0.9, 1.1));
    h = std::min(h, it.foot_y - 1.0F);
    if (h < 8.0F) continue;
    cv::Point2f foot;
    bool ok = false;
    for (int tries = 0; tries < 20 && !ok; ++tries) {
      foot = cv::Point2f(static_cast<float>(rng.uniform(0.3 * h, img.cols - 0.3 * h)), it.foot_y);
      const cv::Rect2f est(foot.x - 0.35F * h, foot.y - h, 0.7F * h, h);
      ok = std::none_of(placed.begin(), placed.end(),
                        [&](const cv::Rect2f& p) { return (p & est).area() > 0.0F; });
      if (ok) placed.push_back(est);
    }
    if (!ok) continue;
    float tilt = static_cast<float>(rng.uniform(-4.0, 4.0));
    if (it.fallen) tilt = (rng.uniform(0, 2) == 0 ? 1.0F : -1.0F) * static_cast<float>(rng.uniform(75.0, 100.0));
    LabeledBox lb;
    lb.box = draw_robot(img, rng, foot, it.fallen ? 0.8F * h : h, tilt, !it.fallen);
    lb.label = it.fallen ? BoxLabel::kFallen : BoxLabel::kRobot;
    if (lb.box.area() > 0.0F) out.robots.push_back(lb);
  }
}

// Camera: blur and noise.
void camera_effects(cv::Mat& img, cv::RNG& rng) {
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.7);
  cv::Mat noise(img.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0, 6);
  cv::Mat img16;
  img.convertTo(img16, CV_16SC3);
  img16 += noise;
  img16.convertTo(img, CV_8UC3);
}

}  // namespace

LabeledImage make_synth_scene(std::uint64_t seed, const SynthOptions& opt) {
  cv::RNG rng(seed * 2654435761ULL + 17);
  LabeledImage out;
  cv::Mat img(opt.size, CV_8UC3);
  if (img.empty()) return out;
  const int horizon = static_cast<int>(opt.size.height * rng.uniform(0.1, 0.3));
  draw_field(img, rng, horizon);
  draw_clutter(img, rng, horizon);
  draw_lines_and_ball(img, rng, horizon);
  draw_robots(img, rng, horizon, opt, out);
  camera_effects(img, rng);
  out.bgr = img;
  return out;
}

}  // namespace twinsight::detect
