#include "twinsight/sim/mesh.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "twinsight/core/angle.hpp"

namespace twinsight::sim {
namespace {

struct KeyHash {
  std::size_t operator()(const std::array<std::int32_t, 3>& k) const {
    std::size_t h = 1469598103934665603ULL;
    for (std::int32_t v : k) {
      h ^= static_cast<std::uint32_t>(v);
      h *= 1099511628211ULL;
    }
    return h;
  }
};

}  // namespace

TriMesh load_binary_stl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open STL file");
  std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < 84) throw std::runtime_error(path + ": too short for a binary STL file");
  std::uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);
  if (data.size() < 84 + static_cast<std::size_t>(count) * 50U) {
    throw std::runtime_error(path + ": binary STL declares " + std::to_string(count) +
                             " triangles but holds " + std::to_string(data.size()) + " bytes");
  }
  TriMesh mesh;
  mesh.triangles.reserve(count);
  std::unordered_map<std::array<std::int32_t, 3>, std::int32_t, KeyHash> index;
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* p = data.data() + 84 + static_cast<std::size_t>(t) * 50U + 12U;  // skip normal
    std::array<std::int32_t, 3> tri{};
    for (int v = 0; v < 3; ++v) {
      float xyz[3];
      std::memcpy(xyz, p + v * 12, 12);
      std::array<std::int32_t, 3> key{};
      std::memcpy(key.data(), xyz, 12);
      auto [it, inserted] = index.try_emplace(key, static_cast<std::int32_t>(mesh.vertices.size()));
      if (inserted) mesh.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
      tri[static_cast<std::size_t>(v)] = it->second;
    }
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

TriMesh simplify_by_clustering(const TriMesh& mesh, float cell_m) {
  if (cell_m <= 0.0F) return mesh;
  std::unordered_map<std::array<std::int32_t, 3>, std::int32_t, KeyHash> cell_index;
  std::vector<Eigen::Vector3f> sums;
  std::vector<int> counts;
  std::vector<std::int32_t> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& v = mesh.vertices[i];
    const std::array<std::int32_t, 3> key{static_cast<std::int32_t>(std::floor(v.x() / cell_m)),
                                          static_cast<std::int32_t>(std::floor(v.y() / cell_m)),
                                          static_cast<std::int32_t>(std::floor(v.z() / cell_m))};
    auto [it, inserted] = cell_index.try_emplace(key, static_cast<std::int32_t>(sums.size()));
    if (inserted) {
      sums.emplace_back(Eigen::Vector3f::Zero());
      counts.push_back(0);
    }
    sums[static_cast<std::size_t>(it->second)] += v;
    counts[static_cast<std::size_t>(it->second)] += 1;
    remap[i] = it->second;
  }
  TriMesh out;
  out.vertices.resize(sums.size());
  for (std::size_t i = 0; i < sums.size(); ++i) {
    out.vertices[i] = sums[i] / static_cast<float>(counts[i]);
  }
  std::set<std::array<std::int32_t, 3>> seen;
  for (const auto& t : mesh.triangles) {
    const std::array<std::int32_t, 3> r{remap[static_cast<std::size_t>(t[0])],
                                        remap[static_cast<std::size_t>(t[1])],
                                        remap[static_cast<std::size_t>(t[2])]};
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;
    // Canonical rotation (keeps winding) to drop duplicates.
    std::array<std::int32_t, 3> c = r;
    while (c[0] != std::min({r[0], r[1], r[2]})) c = {c[1], c[2], c[0]};
    if (!seen.insert(c).second) continue;
    out.triangles.push_back(r);
  }
  return out;
}

Bounds mesh_bounds(const TriMesh& mesh) {
  Bounds b;
  if (mesh.vertices.empty()) return b;
  b.min = b.max = mesh.vertices.front();
  for (const auto& v : mesh.vertices) {
    b.min = b.min.cwiseMin(v);
    b.max = b.max.cwiseMax(v);
  }
  return b;
}

void append_mesh(TriMesh& a, const TriMesh& b) {
  const auto base = static_cast<std::int32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

TriMesh make_box(float sx, float sy, float sz) {
  TriMesh m;
  const float x = sx / 2, y = sy / 2, z = sz / 2;
  m.vertices = {{-x, -y, -z}, {x, -y, -z}, {x, y, -z}, {-x, y, -z},
                {-x, -y, z},  {x, -y, z},  {x, y, z},  {-x, y, z}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  return m;
}

TriMesh make_cylinder(float r, float h, int segments) {
  TriMesh m;
  const int n = std::max(3, segments);
  for (int i = 0; i < n; ++i) {
    const double a = kTwoPi * i / n;
    const float c = static_cast<float>(std::cos(a)) * r, s = static_cast<float>(std::sin(a)) * r;
    m.vertices.emplace_back(c, s, 0.0F);
    m.vertices.emplace_back(c, s, h);
  }
  m.vertices.emplace_back(0.0F, 0.0F, 0.0F);
  m.vertices.emplace_back(0.0F, 0.0F, h);
  const std::int32_t cb = 2 * n, ct = 2 * n + 1;
  for (int i = 0; i < n; ++i) {
    const std::int32_t a0 = 2 * i, a1 = 2 * i + 1, b0 = 2 * ((i + 1) % n), b1 = b0 + 1;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
    m.triangles.push_back({cb, b0, a0});
    m.triangles.push_back({ct, a1, b1});
  }
  return m;
}

TriMesh make_sphere(float r, int segments, int rings) {
  TriMesh m;
  const int ns = std::max(3, segments), nr = std::max(2, rings);
  for (int j = 0; j <= nr; ++j) {
    const double th = kPi * j / nr;
    for (int i = 0; i < ns; ++i) {
      const double ph = kTwoPi * i / ns;
      m.vertices.emplace_back(static_cast<float>(r * std::sin(th) * std::cos(ph)),
                              static_cast<float>(r * std::sin(th) * std::sin(ph)),
                              static_cast<float>(r * std::cos(th)));
    }
  }
  for (int j = 0; j < nr; ++j) {
    for (int i = 0; i < ns; ++i) {
      const std::int32_t a = j * ns + i, b = j * ns + (i + 1) % ns;
      const std::int32_t c = a + ns, d = b + ns;
      if (j > 0) m.triangles.push_back({a, c, b});
      if (j < nr - 1) m.triangles.push_back({b, c, d});
    }
  }
  return m;
}

}  // namespace twinsight::sim
