#include "twinsight/sim/world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "twinsight/core/angle.hpp"
#include "twinsight/sim/ball.hpp"
#include "twinsight/sim/camera_motion.hpp"
#include "twinsight/sim/mesh.hpp"
#include "twinsight/sim/motion.hpp"
#include "twinsight/sim/raster.hpp"
#include "twinsight/sim/robot_model.hpp"

namespace twinsight::sim {

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t tag, std::uint64_t index) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + tag * 0xBF58476D1CE4E5B9ULL +
                    index * 0x94D049BB133111EBULL + 0x1234567ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {

constexpr float kCellM = 0.012F;
#ifndef CULL_SIGN
#define CULL_SIGN 1.0F
#endif  // vertex-clustering cell for the robot meshes

// The robot model is immutable once loaded: share one copy per process.
std::shared_ptr<const RobotModel> shared_model() {
  static std::mutex mu;
  static std::shared_ptr<const RobotModel> model;
  const std::lock_guard<std::mutex> lock(mu);
  if (!model) model = std::make_shared<RobotModel>(RobotModel::load(default_urdf_path(), kCellM));
  return model;
}

// ---- noise ------------------------------------------------------------------
inline std::uint32_t hash2(std::int32_t x, std::int32_t y, std::uint32_t s) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343U ^
                    static_cast<std::uint32_t>(y) * 0xd8163841U ^ s * 0xcb1ab31fU;
  h ^= h >> 13;
  h *= 0x5bd1e995U;
  h ^= h >> 15;
  return h;
}
inline float lattice(std::int32_t x, std::int32_t y, std::uint32_t s) {
  return static_cast<float>(hash2(x, y, s) & 0xFFFFU) / 65535.0F;
}
/// Smooth value noise in [0, 1] at scale 1 (one lattice cell per unit).
float value_noise(double x, double y, std::uint32_t s) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int32_t>(fx), iy = static_cast<std::int32_t>(fy);
  auto sm = [](double t) { return static_cast<float>(t * t * (3.0 - 2.0 * t)); };
  const float tx = sm(x - fx), ty = sm(y - fy);
  const float a = lattice(ix, iy, s), b = lattice(ix + 1, iy, s);
  const float c = lattice(ix, iy + 1, s), d = lattice(ix + 1, iy + 1, s);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

/// The links that carry a team's colour marker (upper arms and shoulders).
bool is_marker_link(const std::string& link) {
  return link.find("upper_arm") != std::string::npos || link.find("shoulder") != std::string::npos;
}

/// A colour's chroma scaled by `saturation` around its mean level (1: unchanged, exactly).
Eigen::Vector3d saturate(const Eigen::Vector3d& c, double saturation) {
  if (saturation == 1.0) return c;
  const Eigen::Vector3d grey = Eigen::Vector3d::Constant(c.mean());
  return (grey + saturation * (c - grey)).cwiseMax(0.0);
}

cv::Vec3b to_bgr(const Eigen::Vector3f& rgb) {
  auto ch = [](float v) {
    v = std::clamp(v, 0.0F, 1.0F);
    return static_cast<std::uint8_t>(std::lround(255.0F * std::pow(v, 1.0F / 1.6F)));
  };
  return {ch(rgb.z()), ch(rgb.y()), ch(rgb.x())};
}

struct Light {
  Eigen::Vector3f dir;  // towards the light, world
  float ambient = 0.42F;
  float diffuse = 0.7F;
};

// ---- mesh drawing ----------------------------------------------------------
struct Projected {
  std::vector<ScreenVertex> sv;
  std::vector<std::uint8_t> ok;
  std::vector<Eigen::Vector3f> world;
};

void project_all(const SimCamera& cam, Projected& p) {
  p.sv.resize(p.world.size());
  p.ok.resize(p.world.size());
  for (std::size_t i = 0; i < p.world.size(); ++i) {
    ScreenVertex& s = p.sv[i];
    p.ok[i] = cam.project(p.world[i], s.u_px, s.v_px, s.depth_m) ? 1 : 0;
  }
}

cv::Vec3b shade(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                const Eigen::Vector3f& cam_pos, const Eigen::Vector3f& rgb, const Light& L) {
  Eigen::Vector3f n = (b - a).cross(c - a);
  const float len = n.norm();
  if (len > 0) n /= len;
  if (n.dot(cam_pos - a) < 0) n = -n;
  const float lam =
      L.ambient + L.diffuse * std::max(0.0F, n.dot(L.dir)) + 0.08F * std::max(0.0F, n.z());
  return to_bgr(rgb * lam);
}

/// Draws a mesh with per-triangle colours (`colors` may be empty: use `rgb`).
void draw_mesh(RenderTarget& t, const SimCamera& cam, const TriMesh& mesh,
               const Eigen::Affine3f& tf, const Eigen::Vector3f& rgb, const Light& L,
               std::uint8_t id, Projected& scratch,
               const std::vector<Eigen::Vector3f>* colors = nullptr) {
  scratch.world.resize(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) scratch.world[i] = tf * mesh.vertices[i];
  project_all(cam, scratch);
  const Eigen::Vector3f cp = cam.position_world().cast<float>();
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const auto& tri = mesh.triangles[k];
    const auto i0 = static_cast<std::size_t>(tri[0]), i1 = static_cast<std::size_t>(tri[1]),
               i2 = static_cast<std::size_t>(tri[2]);
    if (!scratch.ok[i0] || !scratch.ok[i1] || !scratch.ok[i2]) continue;
    const Eigen::Vector3f& col = colors != nullptr ? (*colors)[k % colors->size()] : rgb;
    draw_triangle(t, scratch.sv[i0], scratch.sv[i1], scratch.sv[i2],
                  shade(scratch.world[i0], scratch.world[i1], scratch.world[i2], cp, col, L), id);
  }
}

/// Soft elliptic blob shadow on the ground: full `darkness` inside 60 % of the
/// radii, fading to nothing at the rim.
void draw_shadow(RenderTarget& t, const SimCamera& cam, double cx, double cy, double yaw, double rx,
                 double ry, float darkness) {
  constexpr int kN = 20;
  ScreenVertex centre{};
  if (!cam.project(Eigen::Vector3f(static_cast<float>(cx), static_cast<float>(cy), 0.004F),
                   centre.u_px, centre.v_px, centre.depth_m)) {
    return;
  }
  std::array<ScreenVertex, kN> inner{}, outer{};
  std::array<bool, kN> ok{};
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (int i = 0; i < kN; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double a = kTwoPi * i / kN;
    bool good = true;
    for (int ring = 0; ring < 2; ++ring) {
      const double f = ring == 0 ? 0.6 : 1.0;
      const double lx = f * rx * std::cos(a), ly = f * ry * std::sin(a);
      const Eigen::Vector3f p(static_cast<float>(cx + c * lx - s * ly),
                              static_cast<float>(cy + s * lx + c * ly), 0.004F);
      ScreenVertex& v = ring == 0 ? inner[k] : outer[k];
      good = cam.project(p, v.u_px, v.v_px, v.depth_m) && good;
    }
    ok[k] = good;
  }
  for (int i = 0; i < kN; ++i) {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>((i + 1) % kN);
    if (!ok[a] || !ok[b]) continue;
    shade_triangle(t, centre, inner[a], inner[b], darkness, darkness, darkness);
    shade_triangle(t, inner[a], outer[a], outer[b], darkness, 0.0F, 0.0F);
    shade_triangle(t, inner[a], outer[b], inner[b], darkness, 0.0F, darkness);
  }
}

// ---- human figures (referee, spectators) ---------------------------------
struct HumanLook {
  Eigen::Vector3f shirt, shirt2, trousers, skin, hair, shoes;
  float height_m = 1.75F;
  float girth = 1.0F;
};

struct HumanMeshes {
  TriMesh leg = make_cylinder(0.075F, 0.86F, 10);  // from hip (z = 0) downwards after flip
  TriMesh shoe = make_box(0.26F, 0.11F, 0.08F);
  TriMesh torso_band = make_box(0.36F, 0.23F, 0.12F);
  TriMesh arm = make_cylinder(0.045F, 0.62F, 8);
  TriMesh head = make_sphere(0.105F, 12, 8);
  TriMesh hair = make_sphere(0.11F, 12, 4);
};

const HumanMeshes& human_meshes() {
  static const HumanMeshes m;
  return m;
}

void draw_human(RenderTarget& t, const SimCamera& cam, const HumanLook& look, double x, double y,
                double yaw, double phase, double walk, const Light& L, std::uint8_t id,
                Projected& scratch) {
  const HumanMeshes& hm = human_meshes();
  const float s = look.height_m / 1.75F;
  Eigen::Affine3f base = Eigen::Affine3f::Identity();
  base.translate(Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), 0.0F));
  base.rotate(Eigen::AngleAxisf(static_cast<float>(yaw), Eigen::Vector3f::UnitZ()));
  base.scale(s);
  const float hip_z = 0.9F;
  const float swing = static_cast<float>(0.45 * walk * std::sin(phase));
  for (int side = -1; side <= 1; side += 2) {
    Eigen::Affine3f leg = base;
    leg.translate(Eigen::Vector3f(0.0F, 0.1F * static_cast<float>(side) * look.girth, hip_z));
    leg.rotate(Eigen::AngleAxisf(swing * static_cast<float>(side), Eigen::Vector3f::UnitY()));
    Eigen::Affine3f down = leg;
    down.translate(Eigen::Vector3f(0.0F, 0.0F, -0.86F));
    draw_mesh(t, cam, hm.leg, down, look.trousers, L, id, scratch);
    Eigen::Affine3f shoe = down;
    shoe.translate(Eigen::Vector3f(0.05F, 0.0F, 0.02F));
    draw_mesh(t, cam, hm.shoe, shoe, look.shoes, L, id, scratch);
    Eigen::Affine3f arm = base;
    arm.translate(
        Eigen::Vector3f(0.0F, (0.19F * look.girth + 0.03F) * static_cast<float>(side), 1.45F));
    arm.rotate(Eigen::AngleAxisf(-swing * static_cast<float>(side) * 0.8F + static_cast<float>(kPi),
                                 Eigen::Vector3f::UnitY()));
    draw_mesh(t, cam, hm.arm, arm, look.skin, L, id, scratch);
  }
  // Torso: stacked bands (a striped shirt texture).
  for (int band = 0; band < 5; ++band) {
    Eigen::Affine3f tb = base;
    tb.translate(Eigen::Vector3f(0.0F, 0.0F, hip_z + 0.06F + 0.12F * static_cast<float>(band)));
    tb.scale(Eigen::Vector3f(look.girth, look.girth, 1.0F));
    draw_mesh(t, cam, hm.torso_band, tb, band % 2 == 0 ? look.shirt : look.shirt2, L, id, scratch);
  }
  Eigen::Affine3f head = base;
  head.translate(Eigen::Vector3f(0.0F, 0.0F, 1.62F));
  draw_mesh(t, cam, hm.head, head, look.skin, L, id, scratch);
  head.translate(Eigen::Vector3f(-0.01F, 0.0F, 0.03F));
  draw_mesh(t, cam, hm.hair, head, look.hair, L, id, scratch);
}

HumanLook random_look(std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  auto col = [&] { return Eigen::Vector3f(u(rng), u(rng), u(rng)); };
  HumanLook h;
  h.shirt = col();
  h.shirt2 = u(rng) < 0.5F ? h.shirt : col();
  h.trousers = u(rng) < 0.6F ? Eigen::Vector3f(0.1F, 0.12F, 0.25F) * (0.5F + u(rng)) : col();
  const float sk = 0.35F + 0.6F * u(rng);
  h.skin = Eigen::Vector3f(0.95F, 0.75F, 0.6F) * sk;
  h.hair = Eigen::Vector3f(0.2F, 0.15F, 0.1F) * (0.3F + 2.0F * u(rng));
  h.shoes = Eigen::Vector3f::Constant(0.1F + 0.6F * u(rng));
  h.height_m = 1.55F + 0.35F * u(rng);
  h.girth = 0.85F + 0.35F * u(rng);
  return h;
}

// ---- referee ---------------------------------------------------------------
struct Referee {
  const RefereeConfig* cfg = nullptr;
  double x = 0, y = 0, yaw = 0, phase = 0, walk = 0;
  bool present = false;
  void update(double t) {
    present = false;
    if (cfg == nullptr || !cfg->enabled || cfg->path_m.size() < 4) return;
    const auto& p = cfg->path_m;
    double tt = t - cfg->start_s;
    x = p[0];
    y = p[1];
    walk = 0.0;
    if (tt < 0) return;
    present = true;
    const std::size_t n = p.size() / 2;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double dx = p[2 * i + 2] - p[2 * i], dy = p[2 * i + 3] - p[2 * i + 1];
      const double len = std::hypot(dx, dy);
      const double seg_t = len / cfg->speed_mps;
      if (len > 1e-6) yaw = std::atan2(dy, dx);
      if (tt < seg_t) {
        const double a = tt / seg_t;
        x = p[2 * i] + dx * a;
        y = p[2 * i + 1] + dy * a;
        walk = 1.0;
        phase = kTwoPi * 0.9 * (t - cfg->start_s);
        return;
      }
      tt -= seg_t;
      x = p[2 * i + 2];
      y = p[2 * i + 3];
      if (i + 2 < n) {
        if (tt < cfg->pause_s) return;
        tt -= cfg->pause_s;
      }
    }
    // Path done: the referee has left (or stands at the last point if it is on the field).
  }
};

struct RobotSlot {
  RobotBehaviour behaviour;
  HeadingChannel channel;
  RobotState prev;
};

// ---- the hall (static background) -------------------------------------------
struct WallRect {  // a poster or door on a wall: wall index, span along it and height, m
  int wall;
  double s0, s1, z0, z1;
  Eigen::Vector3d c;  // BGR 0..1
};
struct SunPatch {  // window light on the floor: centre, half sizes, skew (field frame, m)
  double x, y, a, b, skew;
};
struct LineSeg {  // a field line segment (field frame, m)
  double x0, y0, x1, y1;
};

/// What build_background() draws once per camera placement, in field-frame metres
/// and BGR 0..1 colours.
struct HallLayout {
  double fl = 0, fw = 0;  // field half length / half width
  double cx = 0, cy = 0;  // carpet half sizes
  double hx = 0, hy = 0;  // hall walls
  double wall_h = 3.2;
  std::uint32_t s_noise = 0;
  Eigen::Vector3d grass, floor_col;
  std::array<Eigen::Vector3d, 4> wall_col;
  std::vector<WallRect> rects;
  std::vector<SunPatch> patches;
  std::vector<LineSeg> segs;
  double line_half = 0, circle_r = 0.75;

  /// Distance from (x, y) to the nearest field line or the centre circle, m.
  [[nodiscard]] double line_dist(double x, double y) const {
    double d = std::abs(std::hypot(x, y) - circle_r);
    for (const LineSeg& s : segs) {
      const double vx = s.x1 - s.x0, vy = s.y1 - s.y0;
      const double l2 = vx * vx + vy * vy;
      double t = l2 > 0 ? ((x - s.x0) * vx + (y - s.y0) * vy) / l2 : 0.0;
      t = std::clamp(t, 0.0, 1.0);
      d = std::min(d, std::hypot(x - (s.x0 + t * vx), y - (s.y0 + t * vy)));
    }
    return d;
  }
};

std::vector<WallRect> draw_wall_rects(const HallLayout& H, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<WallRect> rects;
  for (int i = 0; i < 14; ++i) {
    WallRect r;
    r.wall = static_cast<int>(u(rng) * 4) % 4;
    const double len = r.wall < 2 ? 2 * H.hy : 2 * H.hx;
    r.s0 = (u(rng) - 0.5) * len;
    const bool door = u(rng) < 0.3;
    r.s1 = r.s0 + (door ? 1.0 : 0.4 + 1.5 * u(rng));
    r.z0 = door ? 0.0 : 0.8 + u(rng);
    r.z1 = door ? 2.1 : r.z0 + 0.3 + 0.9 * u(rng);
    r.c = door ? Eigen::Vector3d(0.25, 0.35, 0.5) * (0.5 + u(rng))
               : Eigen::Vector3d(u(rng), u(rng), u(rng));
    rects.push_back(r);
  }
  return rects;
}

std::vector<SunPatch> draw_sun_patches(const HallLayout& H, int count, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<SunPatch> patches;
  for (int i = 0; i < count; ++i) {
    patches.push_back({(u(rng) - 0.5) * 2 * H.cx, (u(rng) - 0.5) * 2 * H.cy, 0.5 + 1.0 * u(rng),
                       0.3 + 0.6 * u(rng), (u(rng) - 0.5) * 1.2});
  }
  return patches;
}

/// The field's line segments: outline, halfway line, goal areas, penalty marks.
std::vector<LineSeg> field_lines(double fl, double fw) {
  std::vector<LineSeg> segs = {{-fl, -fw, fl, -fw},
                               {-fl, fw, fl, fw},
                               {-fl, -fw, -fl, fw},
                               {fl, -fw, fl, fw},
                               {0, -fw, 0, fw}};
  const double ga = 1.0, gw = 2.5;  // goal area depth / half width
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    const double x0 = sgn * fl, x1 = sgn * (fl - ga);
    segs.push_back({x1, -gw, x1, gw});
    segs.push_back({x0, -gw, x1, -gw});
    segs.push_back({x0, gw, x1, gw});
    const double px = sgn * (fl - 2.1);
    segs.push_back({px - 0.05, 0, px + 0.05, 0});
  }
  return segs;
}

/// Draws the hall's sizes, colours, posters and sun patches from `rng`, in this order.
HallLayout draw_hall(const Scenario& sc, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto& S = sc.scene;
  HallLayout H;
  H.fl = S.field_length_m / 2;
  H.fw = S.field_width_m / 2;
  H.cx = H.fl + S.border_m;
  H.cy = H.fw + S.border_m;
  H.hx = H.cx + 2.5 + 3.0 * u(rng);
  H.hy = H.cy + 2.0 + 3.0 * u(rng);
  H.s_noise = static_cast<std::uint32_t>(rng());
  // Carpet colour (BGR 0..1), with a scenario hue shift.
  const double hs = S.grass_hue_shift;
  H.grass = saturate(
      Eigen::Vector3d(0.14 + 0.08 * hs, 0.40 + 0.06 * u(rng), 0.15 - 0.05 * hs),  // b, g, r
      S.grass_saturation);
  for (auto& c : H.wall_col)
    c = Eigen::Vector3d::Constant(0.3 + 0.35 * u(rng)) +
        Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.12;
  H.floor_col = Eigen::Vector3d(0.42, 0.45, 0.48) + Eigen::Vector3d::Constant(0.15 * u(rng));
  H.rects = draw_wall_rects(H, rng);
  H.patches = draw_sun_patches(H, sc.lighting.sun_patches, rng);
  H.segs = field_lines(H.fl, H.fw);
  H.line_half = S.line_width_m / 2;
  return H;
}

/// The nearest hall wall along the ray cpos + t d (0/1: +y/-y, 2/3: +x/-x) and its t in
/// `t_wall`; -1 and infinity when the ray hits none.
int nearest_wall(const HallLayout& H, const Eigen::Vector3d& cpos, const Eigen::Vector3d& d,
                 double& t_wall) {
  t_wall = std::numeric_limits<double>::infinity();
  int wall = -1;
  if (std::abs(d.x()) > 1e-9) {
    const double t = ((d.x() > 0 ? H.hx : -H.hx) - cpos.x()) / d.x();
    if (t > 0 && t < t_wall) {
      t_wall = t;
      wall = d.x() > 0 ? 2 : 3;
    }
  }
  if (std::abs(d.y()) > 1e-9) {
    const double t = ((d.y() > 0 ? H.hy : -H.hy) - cpos.y()) / d.y();
    if (t > 0 && t < t_wall) {
      t_wall = t;
      wall = d.y() > 0 ? 0 : 1;
    }
  }
  return wall;
}

/// The carpet at ground point p with its lines; `foot` is metres per pixel (roughly).
Eigen::Vector3d carpet_color(const HallLayout& H, const SceneConfig& S, const Eigen::Vector3d& p,
                             double foot) {
  const double n1 = value_noise(p.x() * 60.0, p.y() * 60.0, H.s_noise);    // carpet grain
  const double n2 = value_noise(p.x() * 3.0, p.y() * 3.0, H.s_noise + 1);  // blotches
  const double n3 = value_noise(p.x() * 0.6, p.y() * 0.6, H.s_noise + 2);  // wear
  const double stripe =
      (static_cast<int>(std::floor((p.x() + 10.0) / 0.75)) % 2 == 0) ? 1.05 : 0.96;
  const double grain_w = std::clamp(0.02 / foot, 0.0, 1.0);  // fades where it aliases
  const double tex = S.carpet_texture;
  const double k = stripe * (0.88 + 0.16 * tex * n2 + 0.1 * S.carpet_wear * (n3 - 0.5)) *
                   (1.0 + 0.22 * tex * (n1 - 0.5) * grain_w);
  Eigen::Vector3d col = H.grass * k;
  const double dl = H.line_dist(p.x(), p.y());
  const double cover = std::clamp((H.line_half - dl) / std::max(foot, 1e-4) + 0.5, 0.0, 1.0);
  if (cover > 0) {
    const Eigen::Vector3d white = Eigen::Vector3d::Constant(0.86 + 0.08 * n1);
    col = col * (1 - cover) + white * cover;
  }
  return col;
}

/// Adds the sun patches' light on carpet colour `col` at ground point p to `sa`.
void add_sun(const HallLayout& H, const LightingConfig& lighting, const Eigen::Vector3d& p,
             const Eigen::Vector3d& col, cv::Vec3b& sa) {
  for (const SunPatch& pa : H.patches) {
    const double lx = p.x() - pa.x - pa.skew * (p.y() - pa.y), ly = p.y() - pa.y;
    const double e = std::min(pa.a - std::abs(lx), pa.b - std::abs(ly));
    const double m = std::clamp(e / 0.08, 0.0, 1.0);
    if (m > 0) {
      for (int c = 0; c < 3; ++c) {
        const double add = std::min(255.0, sa[c] + 255.0 * col[c] * m * lighting.sun_strength);
        sa[c] = static_cast<std::uint8_t>(add);
      }
    }
  }
}

/// The hall floor (tiles) beyond the carpet at ground point p.
Eigen::Vector3d floor_color(const HallLayout& H, const Eigen::Vector3d& p) {
  const double n1 = value_noise(p.x() * 8.0, p.y() * 8.0, H.s_noise + 3);
  const double tile =
      (static_cast<int>(std::floor(p.x() / 0.6) + std::floor(p.y() / 0.6)) % 2 == 0) ? 1.0 : 0.94;
  return H.floor_col * tile * (0.9 + 0.2 * n1);
}

/// Wall `wall` (with its posters and doors) or the ceiling above it, at point p.
Eigen::Vector3d wall_color(const HallLayout& H, const Eigen::Vector3d& p, int wall) {
  Eigen::Vector3d col;
  if (p.z() > H.wall_h) {
    col = Eigen::Vector3d::Constant(0.3 + 0.05 * value_noise(p.x(), p.y(), H.s_noise + 4));
    if (std::fmod(std::abs(p.x() + p.y()) + 100.0, 2.0) < 0.15)
      col = Eigen::Vector3d::Constant(0.9);  // lamps
    return col;
  }
  const double s = wall < 2 ? p.x() : p.y();
  col = H.wall_col[static_cast<std::size_t>(wall)] *
        (0.92 + 0.12 * value_noise(s * 4.0, p.z() * 4.0, H.s_noise + 5));
  if (p.z() < 0.12) col *= 0.45;
  for (const WallRect& r : H.rects) {
    if (r.wall == wall && s >= r.s0 && s <= r.s1 && p.z() >= r.z0 && p.z() <= r.z1) {
      col = r.c * (0.9 + 0.2 * value_noise(s * 10, p.z() * 10, H.s_noise + 6));
    }
  }
  return col;
}

/// The hall's colour (BGR 0..1) along the ray cpos + t d, and the t of the hit in `t_hit`;
/// the sun's light on the carpet there is added to `sun`. `f_px`: the focal length.
Eigen::Vector3d hall_pixel(const HallLayout& H, const Scenario& sc, const Eigen::Vector3d& cpos,
                           const Eigen::Vector3d& d, double f_px, double& t_hit, cv::Vec3b& sun) {
  double t_wall = 0;
  const int wall = nearest_wall(H, cpos, d, t_wall);
  const double t_ground =
      d.z() < -1e-9 ? -cpos.z() / d.z() : std::numeric_limits<double>::infinity();
  if (t_ground < t_wall) {
    t_hit = t_ground;
    const Eigen::Vector3d p = cpos + d * t_ground;
    const double foot = t_ground / f_px * 1.5;  // metres per pixel (roughly)
    if (!(std::abs(p.x()) <= H.cx && std::abs(p.y()) <= H.cy)) return floor_color(H, p);
    const Eigen::Vector3d col = carpet_color(H, sc.scene, p, foot);
    add_sun(H, sc.lighting, p, col, sun);
    return col;
  }
  if (std::isfinite(t_wall)) {
    t_hit = t_wall;
    return wall_color(H, cpos + d * t_wall, wall);
  }
  t_hit = 1e3;
  return Eigen::Vector3d::Constant(0.3);
}

}  // namespace

struct World::Impl {
  Scenario sc;
  WorldOptions opt;
  std::uint64_t seed;
  std::shared_ptr<const RobotModel> model;
  SimCamera cam{CameraIntrinsics{}, ObserverPose{}};
  Light light;
  int frame = 0;
  int frames = 0;
  double dt = 1.0 / 30.0;
  RenderTarget bg, target;
  cv::Mat3b sun_add;
  double sun_phase = 0, light_phase = 0, temp_phase = 0;
  cv::Mat3b noise_pos, noise_neg;
  cv::Mat3b vignette;  // per-pixel gain, 255 = 1
  std::mt19937_64 fx_rng;
  std::vector<RobotSlot> robots;
  Referee referee;
  HumanLook referee_look;
  TriMesh ball = make_sphere(0.08F, 14, 9);
  BallMotion ball_motion{BallMotionConfig{}};
  bool bg_stale = false;  // the camera moved since build_background()
  std::vector<Eigen::Vector3f> ball_colors;
  Projected scratch;
  std::vector<Projected> robot_proj;

  cv::Mat1i clutter_integral;      // integral image of the static-clutter mask
  std::vector<cv::Rect> canvases;  // per robot: projected bounds (may leave the image)
  std::vector<std::array<float, 2>> shadow_extent;  // per robot: body extent along its heading

  void build_background();
  void render_hall(const HallLayout& hall);
  void draw_goals(const HallLayout& hall);
  void draw_tables(const HallLayout& hall, std::mt19937_64& rng);
  void draw_people(const HallLayout& hall, std::mt19937_64& rng);
  void draw_boxes(const HallLayout& hall, std::mt19937_64& rng);
  void init_noise();
  void init_vignette();
  void init_robots();
  void init_referee();
  void init_ball();
  SimFrame advance(bool render);
  void move_camera(double t);
  void step_world(double t);
  void compose_background(double t);
  void draw_ball();
  [[nodiscard]] std::vector<cv::Rect> occluder_boxes() const;
  void render_robots(SimFrame& f);
  void apply_light(cv::Mat& img, double t) const;
  void apply_effects(cv::Mat& img);
  /// The teammates' broadcasts sent in (prev_ns, now_ns]; opponents send nothing.
  void broadcast(TimeNs prev_ns, TimeNs now_ns, std::vector<HeadingMessage>& out);
  void pose_robot(std::size_t slot, const RobotState& s);
  void render_robot(std::size_t slot, const RobotState& s, bool need_alone, SimRobotTruth& truth);
  [[nodiscard]] bool touches_clutter(const cv::Rect& r) const;
};

void World::Impl::build_background() {
  const int w = cam.intrinsics().width_px, h = cam.intrinsics().height_px;
  bg.reset(w, h);
  sun_add = cv::Mat3b::zeros(h, w);
  std::mt19937_64 rng(derive_seed(seed, 11, 0));
  const HallLayout hall = draw_hall(sc, rng);
  render_hall(hall);
  // Clutter in 3D: goals, tables, spectators, boxes.
  const cv::Mat1f depth_before = bg.depth.clone();
  if (sc.scene.goals) draw_goals(hall);
  draw_tables(hall, rng);
  draw_people(hall, rng);
  draw_boxes(hall, rng);
  // Static clutter occludes through the depth buffer; the ID buffer holds only
  // dynamic objects. Remember where clutter is, to know which robots it may hide.
  bg.id.setTo(kIdNone);
  cv::Mat1b clutter = (bg.depth < depth_before) / 255;
  cv::integral(clutter, clutter_integral, CV_32S);
}

void World::Impl::render_hall(const HallLayout& hall) {
  const int w = cam.intrinsics().width_px, h = cam.intrinsics().height_px;
  const Eigen::Vector3d cpos = cam.position_world();
  const Eigen::Vector3d axis = cam.camera_from_world().linear().cast<double>().row(2).transpose();
  const double f_px = cam.intrinsics().fx_px;
  for (int v = 0; v < h; ++v) {
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3d d = cam.pixel_ray_world(x, v);
      double t_hit = 0;
      const Eigen::Vector3d col = hall_pixel(hall, sc, cpos, d, f_px, t_hit, sun_add(v, x));
      const double depth = t_hit * d.dot(axis);
      bg.depth(v, x) = static_cast<float>(depth);
      bg.color(v, x) = cv::Vec3b(static_cast<std::uint8_t>(std::clamp(col[0] * 255.0, 0.0, 255.0)),
                                 static_cast<std::uint8_t>(std::clamp(col[1] * 255.0, 0.0, 255.0)),
                                 static_cast<std::uint8_t>(std::clamp(col[2] * 255.0, 0.0, 255.0)));
    }
  }
}

void World::Impl::draw_goals(const HallLayout& hall) {
  const Eigen::Vector3f white(0.9F, 0.9F, 0.9F);
  const TriMesh post = make_cylinder(0.05F, 1.1F, 10);
  const float gy = 1.3F;
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    const auto gx = static_cast<float>(sgn * hall.fl);
    for (int side = -1; side <= 1; side += 2) {
      Eigen::Isometry3f tf = Eigen::Isometry3f::Identity();
      tf.translate(Eigen::Vector3f(gx, gy * static_cast<float>(side), 0.0F));
      draw_mesh(bg, cam, post, tf, white, light, kIdClutter, scratch);
      Eigen::Isometry3f back = Eigen::Isometry3f::Identity();
      back.translate(Eigen::Vector3f(gx + static_cast<float>(sgn) * 0.6F,
                                     gy * static_cast<float>(side), 0.0F));
      draw_mesh(bg, cam, make_cylinder(0.02F, 1.0F, 6), back, Eigen::Vector3f(0.6F, 0.6F, 0.6F),
                light, kIdClutter, scratch);
    }
    Eigen::Isometry3f bar = Eigen::Isometry3f::Identity();
    bar.translate(Eigen::Vector3f(gx, 0.0F, 1.1F));
    draw_mesh(bg, cam, make_box(0.1F, 2.0F * gy + 0.1F, 0.1F), bar, white, light, kIdClutter,
              scratch);
  }
}

namespace {
/// A random point on the carpet border strip or the hall floor beyond it, `margin` m
/// off the field.
Eigen::Vector2d outside_point(const HallLayout& H, double margin, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const double x = (u(rng) - 0.5) * 2 * (H.hx - 0.4), y = (u(rng) - 0.5) * 2 * (H.hy - 0.4);
    if (std::abs(x) > H.fl + margin || std::abs(y) > H.fw + margin) return Eigen::Vector2d(x, y);
  }
  return Eigen::Vector2d(H.hx - 0.5, 0.0);
}
}  // namespace

void World::Impl::draw_tables(const HallLayout& hall, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < sc.scene.tables; ++i) {
    const Eigen::Vector2d p = outside_point(hall, 0.8, rng);
    const double yaw = u(rng) * kPi;
    const Eigen::Vector3f top_col(static_cast<float>(0.4 + 0.4 * u(rng)),
                                  static_cast<float>(0.3 + 0.3 * u(rng)), 0.2F);
    Eigen::Isometry3f tf = Eigen::Isometry3f::Identity();
    tf.translate(Eigen::Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.74F));
    tf.rotate(Eigen::AngleAxisf(static_cast<float>(yaw), Eigen::Vector3f::UnitZ()));
    draw_mesh(bg, cam, make_box(1.4F, 0.7F, 0.04F), tf, top_col, light, kIdClutter, scratch);
    for (int lx = -1; lx <= 1; lx += 2) {
      for (int ly = -1; ly <= 1; ly += 2) {
        Eigen::Isometry3f leg = tf;
        leg.translate(
            Eigen::Vector3f(0.65F * static_cast<float>(lx), 0.3F * static_cast<float>(ly), -0.37F));
        draw_mesh(bg, cam, make_box(0.04F, 0.04F, 0.72F), leg, Eigen::Vector3f(0.2F, 0.2F, 0.2F),
                  light, kIdClutter, scratch);
      }
    }
    // A laptop / box on top.
    Eigen::Isometry3f box = tf;
    box.translate(Eigen::Vector3f(0.2F, 0.0F, 0.12F));
    draw_mesh(bg, cam, make_box(0.35F, 0.3F, 0.2F), box,
              Eigen::Vector3f(static_cast<float>(u(rng)), static_cast<float>(u(rng)),
                              static_cast<float>(u(rng))),
              light, kIdClutter, scratch);
  }
}

void World::Impl::draw_people(const HallLayout& hall, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < sc.scene.people; ++i) {
    const Eigen::Vector2d p = outside_point(hall, 0.5, rng);
    const HumanLook look = random_look(rng);
    const double yaw = std::atan2(-p.y(), -p.x()) + (u(rng) - 0.5);
    draw_human(bg, cam, look, p.x(), p.y(), yaw, 0.0, 0.0, light, kIdClutter, scratch);
  }
}

void World::Impl::draw_boxes(const HallLayout& hall, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 4; ++i) {  // boxes, bags, a bench
    const Eigen::Vector2d p = outside_point(hall, 0.6, rng);
    Eigen::Isometry3f tf = Eigen::Isometry3f::Identity();
    const auto sz = static_cast<float>(0.2 + 0.5 * u(rng));
    tf.translate(Eigen::Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()), sz / 2));
    tf.rotate(Eigen::AngleAxisf(static_cast<float>(u(rng) * kPi), Eigen::Vector3f::UnitZ()));
    draw_mesh(bg, cam, make_box(sz * 1.4F, sz, sz), tf,
              Eigen::Vector3f(static_cast<float>(u(rng)), static_cast<float>(u(rng)),
                              static_cast<float>(u(rng))),
              light, kIdClutter, scratch);
  }
}

namespace {
/// Screen bounds of a world box (corners projected), empty if none projects.
cv::Rect project_box(const SimCamera& cam, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  float u0 = 1e9F, u1 = -1e9F, v0 = 1e9F, v1 = -1e9F;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f p((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                            (i & 4) ? hi.z() : lo.z());
    float u = 0, v = 0, z = 0;
    if (!cam.project(p, u, v, z)) continue;
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
  }
  if (u1 < u0) return {};
  return {cv::Point(static_cast<int>(u0) - 2, static_cast<int>(v0) - 2),
          cv::Point(static_cast<int>(u1) + 3, static_cast<int>(v1) + 3)};
}
}  // namespace

void World::Impl::pose_robot(std::size_t slot, const RobotState& s) {
  const std::vector<double> q = joint_angles(*model, s);
  const auto fk = model->forward_kinematics(q);
  Projected& P = robot_proj[slot];
  // Pose: yaw and fall tilt about the ground point under the trunk.
  const float standing_trunk_h = 0.5F;
  Eigen::Isometry3f body = Eigen::Isometry3f::Identity();
  body.rotate(Eigen::AngleAxisf(static_cast<float>(s.yaw_rad), Eigen::Vector3f::UnitZ()));
  body.rotate(Eigen::AngleAxisf(static_cast<float>(s.tilt_rad), Eigen::Vector3f::UnitY()));
  body.translate(Eigen::Vector3f(0.0F, 0.0F, standing_trunk_h));
  std::size_t n = 0;
  for (const auto& part : model->parts()) n += part.mesh.vertices.size();
  P.world.resize(n);
  std::size_t k = 0;
  float zmin = std::numeric_limits<float>::max();
  for (const auto& part : model->parts()) {
    const Eigen::Isometry3f tf = body * fk[static_cast<std::size_t>(part.link)].cast<float>();
    for (const auto& v : part.mesh.vertices) {
      P.world[k] = tf * v;
      zmin = std::min(zmin, P.world[k].z());
      ++k;
    }
  }
  const Eigen::Vector3f off(static_cast<float>(s.x_m), static_cast<float>(s.y_m), -zmin);
  float lx0 = 1e9F, lx1 = -1e9F;
  const float c = std::cos(static_cast<float>(s.yaw_rad)),
              sn = std::sin(static_cast<float>(s.yaw_rad));
  for (auto& p : P.world) {
    lx0 = std::min(lx0, c * p.x() + sn * p.y());
    lx1 = std::max(lx1, c * p.x() + sn * p.y());
    p += off;
  }
  project_all(cam, P);
  const int w = target.color.cols, h = target.color.rows;
  float u0 = 1e9F, u1 = -1e9F, v0 = 1e9F, v1 = -1e9F;
  for (std::size_t i = 0; i < P.sv.size(); ++i) {
    if (!P.ok[i]) continue;
    u0 = std::min(u0, P.sv[i].u_px);
    u1 = std::max(u1, P.sv[i].u_px);
    v0 = std::min(v0, P.sv[i].v_px);
    v1 = std::max(v1, P.sv[i].v_px);
  }
  cv::Rect canvas;
  if (u1 >= u0) {
    canvas = cv::Rect(
        cv::Point(static_cast<int>(std::floor(u0)) - 1, static_cast<int>(std::floor(v0)) - 1),
        cv::Point(static_cast<int>(std::ceil(u1)) + 2, static_cast<int>(std::ceil(v1)) + 2));
    canvas &= cv::Rect(-w / 2, -h / 2, 2 * w, 2 * h);
  }
  canvases[slot] = canvas;
  shadow_extent[slot] = {lx0, lx1};
}

bool World::Impl::touches_clutter(const cv::Rect& r0) const {
  const cv::Rect r = r0 & cv::Rect(0, 0, clutter_integral.cols - 1, clutter_integral.rows - 1);
  if (r.area() <= 0) return false;
  const int sum = clutter_integral(r.y + r.height, r.x + r.width) -
                  clutter_integral(r.y, r.x + r.width) - clutter_integral(r.y + r.height, r.x) +
                  clutter_integral(r.y, r.x);
  return sum > 0;
}

void World::Impl::broadcast(TimeNs prev_ns, TimeNs now_ns, std::vector<HeadingMessage>& out) {
  for (auto& r : robots) {
    if (r.behaviour.config().team == RobotTeam::kOpponent) continue;
    const RobotState& a = r.prev;
    const RobotState& b = r.behaviour.state();
    r.channel.generate(prev_ns, now_ns, a.yaw_rad, b.yaw_rad, a.x_m, a.y_m, b.x_m, b.y_m, out);
  }
}

void World::Impl::render_robot(std::size_t slot, const RobotState& s, bool need_alone,
                               SimRobotTruth& truth) {
  Projected& P = robot_proj[slot];
  const float lx0 = shadow_extent[slot][0], lx1 = shadow_extent[slot][1];
  const float c = std::cos(static_cast<float>(s.yaw_rad)),
              sn = std::sin(static_cast<float>(s.yaw_rad));
  // Shadow first (it darkens the ground only).
  const double along = 0.5 * (lx0 + lx1);
  const Eigen::Vector2d ld(-light.dir.x(), -light.dir.y());
  const double sh = 0.12 / std::tan(deg_to_rad(sc.lighting.light_elevation_deg));
  draw_shadow(target, cam, s.x_m + c * along + ld.x() * sh, s.y_m + sn * along + ld.y() * sh,
              s.yaw_rad, std::max(0.2, 0.5 * (lx1 - lx0) + 0.1), 0.22, s.fallen() ? 0.3F : 0.42F);
  const int w = target.color.cols, h = target.color.rows;
  const std::uint8_t id = static_cast<std::uint8_t>(slot + 1);
  const Eigen::Vector3f cp = cam.position_world().cast<float>();
  const cv::Rect canvas = canvases[slot];
  cv::Mat1b alone;
  if (need_alone && canvas.area() > 0) alone = cv::Mat1b::zeros(canvas.height, canvas.width);
  const bool opponent = robots[slot].behaviour.config().team == RobotTeam::kOpponent;
  const auto& marker = sc.scene.opponent_marker_rgb;
  const Eigen::Vector3f marker_rgb(static_cast<float>(marker[0]), static_cast<float>(marker[1]),
                                   static_cast<float>(marker[2]));
  std::size_t base = 0;
  for (const auto& part : model->parts()) {
    const Eigen::Vector3f& rgb =
        opponent && is_marker_link(model->link_names()[static_cast<std::size_t>(part.link)])
            ? marker_rgb
            : part.rgb;
    for (const auto& tri : part.mesh.triangles) {
      const std::size_t i0 = base + static_cast<std::size_t>(tri[0]),
                        i1 = base + static_cast<std::size_t>(tri[1]),
                        i2 = base + static_cast<std::size_t>(tri[2]);
      if (!P.ok[i0] || !P.ok[i1] || !P.ok[i2]) continue;
      if (CULL_SIGN * screen_area2(P.sv[i0], P.sv[i1], P.sv[i2]) > 0.0F) continue;  // back face
      draw_triangle(target, P.sv[i0], P.sv[i1], P.sv[i2],
                    shade(P.world[i0], P.world[i1], P.world[i2], cp, rgb, light), id);
      if (!alone.empty()) cover_triangle(alone, canvas.tl(), P.sv[i0], P.sv[i1], P.sv[i2]);
    }
    base += part.mesh.vertices.size();
  }
  truth.alone_px = alone.empty() ? -1 : cv::countNonZero(alone);  // -1: unoccluded, set later
  truth.abs_heading_rad = wrap_angle(s.yaw_rad);
  truth.fallen = s.fallen();
  const Eigen::Vector3d obs = cam.world_to_observer(Eigen::Vector3d(s.x_m, s.y_m, 0.0));
  truth.ground_x_m = obs.x();
  truth.ground_y_m = obs.y();
  const double bearing = std::atan2(obs.y(), obs.x());
  truth.rel_heading_rad = wrap_angle(s.yaw_rad - (cam.pose().heading_rad + bearing));
  truth.box = canvas & cv::Rect(0, 0, w, h);  // search region for the ID scan (after all drawing)
}

World::World(const Scenario& scenario, std::uint64_t seed, const WorldOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.sc = scenario;
  I.opt = options;
  I.seed = seed;
  I.model = shared_model();
  I.frames = scenario.frame_count();
  I.dt = 1.0 / scenario.fps;
  SimCamera full(scenario.intrinsics, scenario.observer);
  I.cam = (options.width_px > 0 && options.height_px > 0)
              ? full.scaled(options.width_px, options.height_px)
              : full;
  const double az = deg_to_rad(scenario.lighting.light_azimuth_deg);
  const double el = deg_to_rad(scenario.lighting.light_elevation_deg);
  I.light.dir = Eigen::Vector3f(static_cast<float>(std::cos(el) * std::cos(az)),
                                static_cast<float>(std::cos(el) * std::sin(az)),
                                static_cast<float>(std::sin(el)));
  I.build_background();
  std::mt19937_64 rng(derive_seed(seed, 12, 0));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  I.sun_phase = u(rng) * kTwoPi;
  I.light_phase = u(rng) * kTwoPi;
  I.temp_phase = u(rng) * kTwoPi;
  I.init_noise();
  I.fx_rng.seed(derive_seed(seed, 14, 0));
  I.init_vignette();
  I.init_robots();
  I.init_referee();
  I.init_ball();
}

void World::Impl::init_noise() {
  // Sensor noise tiles (a positive and a negative part), larger than the image
  // so that each frame reads them at a random offset.
  if (sc.effects.noise_sigma <= 0) return;
  const int w = cam.intrinsics().width_px, h = cam.intrinsics().height_px;
  cv::Mat noise(h + 64, w + 64, CV_32FC3);
  cv::RNG cvrng(derive_seed(seed, 13, 0));
  cvrng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(sc.effects.noise_sigma));
  cv::Mat pos, neg;
  cv::max(noise, 0.0, pos);
  cv::max(-noise, 0.0, neg);
  pos.convertTo(noise_pos, CV_8UC3);
  neg.convertTo(noise_neg, CV_8UC3);
}

void World::Impl::init_vignette() {
  if (sc.effects.vignetting <= 0) return;
  const int w = cam.intrinsics().width_px, h = cam.intrinsics().height_px;
  vignette.create(h, w);
  const double r0 = std::hypot(w / 2.0, h / 2.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double r = std::hypot(x - w / 2.0, y - h / 2.0) / r0;
      const auto g =
          static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - sc.effects.vignetting * r * r)));
      vignette(y, x) = cv::Vec3b(g, g, g);
    }
  }
}

void World::Impl::init_robots() {
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    const RobotConfig& rc = sc.robots[i];
    robots.push_back(RobotSlot{
        RobotBehaviour(rc, derive_seed(seed, 1, i)),
        HeadingChannel(rc.id, sc.network, derive_seed(seed, 2, i), opt.start_ns), RobotState{}});
    robots.back().prev = robots.back().behaviour.state();
  }
  robot_proj.resize(sc.robots.size());
  canvases.resize(sc.robots.size());
  shadow_extent.resize(sc.robots.size());
}

void World::Impl::init_referee() {
  referee.cfg = &sc.scene.referee;
  referee_look.shirt = Eigen::Vector3f(0.05F, 0.05F, 0.05F);
  referee_look.shirt2 = Eigen::Vector3f(0.9F, 0.8F, 0.1F);
  referee_look.trousers = Eigen::Vector3f(0.05F, 0.05F, 0.06F);
  referee_look.skin = Eigen::Vector3f(0.8F, 0.6F, 0.45F);
  referee_look.hair = Eigen::Vector3f(0.15F, 0.1F, 0.05F);
  referee_look.shoes = Eigen::Vector3f(0.9F, 0.9F, 0.9F);
}

void World::Impl::init_ball() {
  const SceneConfig& S = sc.scene;
  BallMotionConfig b;
  b.x_m = S.ball_x_m;
  b.y_m = S.ball_y_m;
  b.vx_mps = S.ball_vx_mps;
  b.vy_mps = S.ball_vy_mps;
  b.friction_mps2 = S.ball_friction_mps2;
  b.kicks = S.ball_kicks;
  b.half_length_m = S.field_length_m / 2 + S.border_m;
  b.half_width_m = S.field_width_m / 2 + S.border_m;
  ball_motion = BallMotion(b);
  for (std::size_t t = 0; t < ball.triangles.size(); ++t) {
    ball_colors.push_back((t / 2 + t / 27) % 5 == 0 ? Eigen::Vector3f(0.08F, 0.08F, 0.08F)
                                                    : Eigen::Vector3f(0.95F, 0.95F, 0.95F));
  }
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

bool World::done() const { return impl_->frame >= impl_->frames; }
int World::frame_index() const { return impl_->frame; }
TimeNs World::next_stamp_ns() const {
  return impl_->opt.start_ns + from_seconds(impl_->frame * impl_->dt);
}
int World::frame_count() const { return impl_->frames; }
const SimCamera& World::camera() const { return impl_->cam; }
const Scenario& World::scenario() const { return impl_->sc; }

SimFrame World::step() { return impl_->advance(true); }
SimFrame World::skip() { return impl_->advance(false); }

namespace {
/// Ground truth of robot `id` from the ID buffer, searched in `tr.box` (its canvas): the
/// visible pixel count and fraction, the tight box and the mean of its lowest row.
void read_truth(const cv::Mat& id_buffer, std::uint8_t id, SimRobotTruth& tr) {
  const cv::Rect region = tr.box;
  tr.box = cv::Rect();
  int n = 0, x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1;
  long foot_sum = 0;
  int foot_n = 0;
  for (int y = region.y; y < region.y + region.height; ++y) {
    const std::uint8_t* row = id_buffer.ptr<std::uint8_t>(y);
    for (int x = region.x; x < region.x + region.width; ++x) {
      if (row[x] != id) continue;
      ++n;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      if (y > y1) {
        y1 = y;
        foot_sum = 0;
        foot_n = 0;
      }
      if (y == y1) {
        foot_sum += x;
        ++foot_n;
      }
    }
  }
  tr.visible_px = n;
  if (tr.alone_px < 0) tr.alone_px = n;  // nothing could hide it
  if (n > 0 && tr.alone_px > 0) {
    tr.visible_fraction = std::min(1.0, static_cast<double>(n) / tr.alone_px);
    tr.box = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    tr.foot_px = cv::Point2f(static_cast<float>(foot_sum) / static_cast<float>(foot_n),
                             static_cast<float>(y1));
  }
}

/// A line kernel `len` px long at angle `a` rad, summing to 1 (camera shake).
cv::Mat motion_blur_kernel(int len, double a) {
  const int ks = len | 1;
  cv::Mat kernel = cv::Mat::zeros(ks, ks, CV_32F);
  for (int i = 0; i < len; ++i) {
    const double s = i - (len - 1) / 2.0;
    const int kx = std::clamp(static_cast<int>(std::lround(ks / 2 + s * std::cos(a))), 0, ks - 1);
    const int ky = std::clamp(static_cast<int>(std::lround(ks / 2 + s * std::sin(a))), 0, ks - 1);
    kernel.at<float>(ky, kx) += 1.0F;
  }
  kernel /= cv::sum(kernel)[0];
  return kernel;
}
}  // namespace

SimFrame World::Impl::advance(bool render) {
  SimFrame f;
  f.index = frame;
  const double t = frame * dt;
  f.stamp_ns = opt.start_ns + from_seconds(t);
  move_camera(t);
  f.observer = cam.pose();
  const TimeNs prev_ns =
      frame == 0 ? opt.start_ns - from_seconds(dt) : opt.start_ns + from_seconds((frame - 1) * dt);
  step_world(t);
  if (render) {
    compose_background(t);
    draw_ball();
    render_robots(f);
    if (referee.present) {
      draw_shadow(target, cam, referee.x, referee.y, referee.yaw, 0.45, 0.4, 0.4F);
      draw_human(target, cam, referee_look, referee.x, referee.y, referee.yaw, referee.phase,
                 referee.walk, light, kIdReferee, scratch);
    }
    for (std::size_t i = 0; i < f.robots.size(); ++i)
      read_truth(target.id, static_cast<std::uint8_t>(i + 1), f.robots[i]);
    // Camera: light level and colour, optics blur, shake blur, noise, JPEG.
    cv::Mat img = target.color;
    apply_light(img, t);
    if (opt.effects) apply_effects(img);
    f.bgr = img;
    if (opt.keep_id_buffer) f.id = target.id.clone();
  }
  // Heading broadcasts sent during (prev, now].
  broadcast(prev_ns, f.stamp_ns, f.headings);
  ++frame;
  return f;
}

void World::Impl::move_camera(double t) {
  if (!sc.camera_motion.enabled) return;  // a moving observer: new pose, background re-rendered
  const ObserverPose p = observer_at(sc.observer, sc.camera_motion, t);
  const ObserverPose& c = cam.pose();
  if (p.x_m != c.x_m || p.y_m != c.y_m || p.heading_rad != c.heading_rad ||
      p.cam_height_m != c.cam_height_m || p.cam_pitch_rad != c.cam_pitch_rad ||
      p.cam_roll_rad != c.cam_roll_rad) {
    cam = SimCamera(cam.intrinsics(), p);
    bg_stale = true;
  }
}

void World::Impl::step_world(double t) {
  // Advance the world to time t (frame 0 shows the initial state).
  if (frame > 0) {
    for (auto& r : robots) {
      r.prev = r.behaviour.state();
      r.behaviour.step(dt);
    }
    ball_motion.step((frame - 1) * dt, dt);
  }
  referee.update(t);
}

void World::Impl::compose_background(double t) {
  const LightingConfig& L = sc.lighting;
  if (bg_stale) {
    build_background();
    bg_stale = false;
  }
  // Background with the sun patches of this instant.
  bg.depth.copyTo(target.depth);
  bg.id.copyTo(target.id);
  target.color = cv::Mat3b();  // a fresh buffer: it becomes the frame's image
  if (L.sun_patches > 0) {
    const double s = 0.5 + 0.5 * std::sin(kTwoPi * t / L.sun_variation_period_s + sun_phase);
    cv::addWeighted(bg.color, 1.0, sun_add, s, 0.0, target.color);
  } else {
    bg.color.copyTo(target.color);
  }
}

void World::Impl::draw_ball() {
  // Ball, referee, robots (shadows go down before the bodies).
  if (!sc.scene.ball) return;
  const BallState& b = ball_motion.state();  // the start position unless it rolls
  draw_shadow(target, cam, b.x_m, b.y_m, 0.0, 0.12, 0.12, 0.4F);
  Eigen::Isometry3f tf = Eigen::Isometry3f::Identity();
  tf.translate(Eigen::Vector3f(static_cast<float>(b.x_m), static_cast<float>(b.y_m), 0.08F));
  if (ball_motion.animated()) tf.rotate(b.orientation);
  draw_mesh(target, cam, ball, tf, Eigen::Vector3f::Ones(), light, kIdBall, scratch, &ball_colors);
}

std::vector<cv::Rect> World::Impl::occluder_boxes() const {
  std::vector<cv::Rect> occluders;
  if (referee.present) {
    const auto rx = static_cast<float>(referee.x), ry = static_cast<float>(referee.y);
    occluders.push_back(
        project_box(cam, {rx - 0.45F, ry - 0.45F, 0.0F}, {rx + 0.45F, ry + 0.45F, 1.95F}));
  }
  if (sc.scene.ball) {
    const BallState& b = ball_motion.state();
    const auto bx = static_cast<float>(b.x_m), by = static_cast<float>(b.y_m);
    occluders.push_back(
        project_box(cam, {bx - 0.09F, by - 0.09F, 0.0F}, {bx + 0.09F, by + 0.09F, 0.17F}));
  }
  return occluders;
}

void World::Impl::render_robots(SimFrame& f) {
  f.robots.resize(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) pose_robot(i, robots[i].behaviour.state());
  // Which robots can be hidden (by each other, the referee, the ball, clutter or
  // the image border)? Only those need their unoccluded mask rendered.
  const std::vector<cv::Rect> occluders = occluder_boxes();
  const cv::Rect image(0, 0, cam.intrinsics().width_px, cam.intrinsics().height_px);
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const cv::Rect c = canvases[i];
    bool need = (c & image) != c || touches_clutter(c);
    for (const cv::Rect& o : occluders) need = need || (c & o).area() > 0;
    for (std::size_t j = 0; j < robots.size(); ++j)
      need = need || (j != i && (c & canvases[j]).area() > 0);
    f.robots[i].robot_id = robots[i].behaviour.config().id;
    render_robot(i, robots[i].behaviour.state(), need, f.robots[i]);
  }
}

void World::Impl::apply_light(cv::Mat& img, double t) const {
  const LightingConfig& L = sc.lighting;
  double gain =
      L.intensity * sc.effects.exposure_gain *
      (1.0 + L.intensity_variation * std::sin(kTwoPi * t / L.variation_period_s + light_phase)) *
      (1.0 + L.flicker_amplitude * std::sin(kTwoPi * L.flicker_hz * t));
  const double temp =
      L.color_temperature_k + L.color_temperature_variation_k *
                                  std::sin(kTwoPi * t / (1.7 * L.variation_period_s) + temp_phase);
  const double w = std::clamp((5500.0 - temp) / 3000.0, -1.0, 1.0);  // + = warm
  const std::array<double, 3> ch{gain * (1.0 - 0.22 * w), gain * (1.0 - 0.03 * w),
                                 gain * (1.0 + 0.2 * w)};
  if (!(std::abs(ch[0] - 1) + std::abs(ch[1] - 1) + std::abs(ch[2] - 1) > 1e-3)) return;
  cv::Mat lut(1, 256, CV_8UC3);
  for (int i = 0; i < 256; ++i) {
    for (int c = 0; c < 3; ++c) {
      lut.at<cv::Vec3b>(0, i)[c] =
          cv::saturate_cast<std::uint8_t>(i * ch[static_cast<std::size_t>(c)]);
    }
  }
  cv::LUT(img, lut, img);
}

void World::Impl::apply_effects(cv::Mat& img) {
  const EffectsConfig& E = sc.effects;
  if (!vignette.empty()) cv::multiply(img, vignette, img, 1.0 / 255.0);
  if (E.blur_sigma_px > 0.05) cv::GaussianBlur(img, img, cv::Size(0, 0), E.blur_sigma_px);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r_blur = u(fx_rng), r_len = u(fx_rng), r_ang = u(fx_rng);
  if (r_blur < E.motion_blur_prob) {
    const int len =
        std::max(2, static_cast<int>(std::lround(E.motion_blur_px * (0.3 + 0.7 * r_len))));
    cv::filter2D(img, img, -1, motion_blur_kernel(len, r_ang * kPi));
  }
  if (!noise_pos.empty()) {
    const int ox = static_cast<int>(u(fx_rng) * 63), oy = static_cast<int>(u(fx_rng) * 63);
    const cv::Rect roi(ox, oy, img.cols, img.rows);
    cv::add(img, noise_pos(roi), img);
    cv::subtract(img, noise_neg(roi), img);
  }
  if (E.jpeg_quality > 0) {
    std::vector<std::uint8_t> buf;
    cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, E.jpeg_quality});
    img = cv::imdecode(buf, cv::IMREAD_COLOR);
  }
}

}  // namespace twinsight::sim
