// Triangle meshes for the synthetic world: binary STL loading, simplification
// by vertex clustering, and a few primitives (box, cylinder, sphere) for the
// scene. Plain data and pure functions; thread-compatible. Units: metres.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace twinsight::sim {

/// Indexed triangle mesh. Counter-clockwise winding seen from outside (as STL).
struct TriMesh {
  std::vector<Eigen::Vector3f> vertices;  ///< Metres.
  std::vector<std::array<std::int32_t, 3>> triangles;
};

struct Bounds {
  Eigen::Vector3f min = Eigen::Vector3f::Constant(0.0F);
  Eigen::Vector3f max = Eigen::Vector3f::Constant(0.0F);
};

/// Loads a binary STL file (80-byte header, u32 count, 50 bytes per triangle)
/// and welds identical vertices. Throws std::runtime_error naming the file when
/// it cannot be read or its size does not match its triangle count.
TriMesh load_binary_stl(const std::string& path);

/// Vertex clustering: snaps vertices to a grid of `cell_m` cells (each cell's
/// vertices merge into their mean) and drops triangles that collapse.
TriMesh simplify_by_clustering(const TriMesh& mesh, float cell_m);

[[nodiscard]] Bounds mesh_bounds(const TriMesh& mesh);

/// Axis-aligned box centred at the origin with the given full sizes.
TriMesh make_box(float size_x_m, float size_y_m, float size_z_m);
/// Cylinder along +z from z = 0 to z = height_m, `segments` around.
TriMesh make_cylinder(float radius_m, float height_m, int segments);
/// UV sphere centred at the origin.
TriMesh make_sphere(float radius_m, int segments, int rings);
/// Appends `b` to `a` (indices shifted).
void append_mesh(TriMesh& a, const TriMesh& b);

}  // namespace twinsight::sim
