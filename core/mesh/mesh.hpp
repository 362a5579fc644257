#pragma once
// Hexahedral meshes and their generators. A Mesh is plain data
// (structure of arrays); generators build it once before the run.
//
// Node order of a hexahedron: 0-1-2-3 counter-clockwise seen from +z on the
// bottom face, 4-5-6-7 above them, so that the reference volume is positive.
#include <array>
#include <cstddef>
#include <vector>

namespace crater {

struct Mesh {
  std::vector<double> x, y, z;       // m, node positions
  std::vector<int> connectivity;     // 8 node indices per element

  std::size_t node_count() const { return x.size(); }
  std::size_t element_count() const { return connectivity.size() / 8; }
  int add_node(double px, double py, double pz);
  void add_element(const std::array<int, 8>& nodes);
  // Appends another mesh (node indices shifted).
  void append(const Mesh& other);
  void translate(double dx, double dy, double dz);
  // Turns the mesh by `angle` (rad) about the y axis through the origin:
  // (x, z) -> (x cos a - z sin a, x sin a + z cos a), so -z turns toward +x.
  void rotate_about_y(double angle);
};

// The elements of `mesh` whose centre has y > 0 and the nodes they use, in
// their order: the half model of a body symmetric about y = 0. Nodes within
// `tolerance` of y = 0 are put on it exactly (its symmetry plane).
Mesh half_with_positive_y(const Mesh& mesh, double tolerance);

// Coordinates from `from` to `to` in `cells` equal steps.
std::vector<double> uniform_axis(double from, double to, int cells);

// Coordinates from 0 to `length`: uniform cells of `size` up to `uniform_extent`,
// then cells growing geometrically by at most `growth` per cell to `length`.
std::vector<double> graded_axis(double length, double uniform_extent, double size, double growth);

// Box of hexahedra on the tensor grid of the three coordinate lists.
Mesh make_box_mesh(const std::vector<double>& xs, const std::vector<double>& ys,
                   const std::vector<double>& zs);

// Circumradius of the regular polygon of `segments` sides whose area is that
// of the circle of `radius`: where a faceted surface puts its nodes so that
// the meshed section keeps the circle's area.
double area_preserving_rim_radius(double radius, int segments);

// Cylinder with its axis along z from zs.front() to zs.back(), meshed as an
// O-grid (butterfly): a square core and curved outer blocks, so that the
// surface is round. The rim nodes lie on the area-preserving radius, so the
// section has the circle's area exactly (the mass and frontal area of the
// body are those of the cylinder at any mesh). `cells_across` cells across the core edge (each quarter)
// and `radial_cells` cells from the core to the surface. `quarter` keeps only
// x >= 0, y >= 0 (symmetry planes x = 0 and y = 0).
Mesh make_cylinder_mesh(double radius, const std::vector<double>& zs, int cells_across,
                        int radial_cells, bool quarter);

}  // namespace crater
