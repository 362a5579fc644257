#pragma once
// Geometry of the Flanagan-Belytschko uniform-strain hexahedron.
//
// The mean gradient operator is the volume derivative B_I = ∂V/∂x_I
// (= ∫ ∂N_I/∂x dV for the trilinear map), which is exact for any hexahedron:
// Σ_I x_I ⊗ B_I = V·1 (a linear velocity field gives the exact rate of
// deformation) and V = (1/3) Σ_I x_I · B_I because V is homogeneous of
// degree 3 in the nodal coordinates.
#include <algorithm>
#include <cmath>

#include "base/lanes.hpp"
#include "mesh/hex_faces.hpp"

namespace crater {

// T = double: one element; T = Lanes: kLanes elements, lane l each (base/lanes.hpp).
template <class T>
struct HexCoordinatesOf {
  T x[8], y[8], z[8];
};
using HexCoordinates = HexCoordinatesOf<double>;

template <class T>
struct HexGradientOf {
  T bx[8], by[8], bz[8];  // ∂V/∂x_I, m^2
};
using HexGradient = HexGradientOf<double>;

namespace hex_detail {

// ∂V/∂x of one node from six of its neighbours' coordinates (the FB closed
// form, 1/12 of sums of pair products); the neighbour order per node is
// kNeighbours below.
template <class T>
inline void volume_derivative(const T* x, const T* y, const T* z, const int* n, T& dx, T& dy, T& dz) {
  const T x0 = x[n[0]], x1 = x[n[1]], x2 = x[n[2]], x3 = x[n[3]], x4 = x[n[4]], x5 = x[n[5]];
  const T y0 = y[n[0]], y1 = y[n[1]], y2 = y[n[2]], y3 = y[n[3]], y4 = y[n[4]], y5 = y[n[5]];
  const T z0 = z[n[0]], z1 = z[n[1]], z2 = z[n[2]], z3 = z[n[3]], z4 = z[n[4]], z5 = z[n[5]];
  constexpr double twelfth = 1.0 / 12.0;
  dx = twelfth * ((y1 + y2) * (z0 + z1) - (y0 + y1) * (z1 + z2) + (y0 + y4) * (z3 + z4) -
                  (y3 + y4) * (z0 + z4) - (y2 + y5) * (z3 + z5) + (y3 + y5) * (z2 + z5));
  dy = twelfth * (-(x1 + x2) * (z0 + z1) + (x0 + x1) * (z1 + z2) - (x0 + x4) * (z3 + z4) +
                  (x3 + x4) * (z0 + z4) + (x2 + x5) * (z3 + z5) - (x3 + x5) * (z2 + z5));
  dz = twelfth * (-(y1 + y2) * (x0 + x1) + (y0 + y1) * (x1 + x2) - (y0 + y4) * (x3 + x4) +
                  (y3 + y4) * (x0 + x4) + (y2 + y5) * (x3 + x5) - (y3 + y5) * (x2 + x5));
}

// For each node: its three edge neighbours in order around it, then the
// three nodes diagonally across the faces it touches.
inline constexpr int kNeighbours[8][6] = {
    {1, 2, 3, 4, 5, 7}, {2, 3, 0, 5, 6, 4}, {3, 0, 1, 6, 7, 5}, {0, 1, 2, 7, 4, 6},
    {7, 6, 5, 0, 3, 1}, {4, 7, 6, 1, 0, 2}, {5, 4, 7, 2, 1, 3}, {6, 5, 4, 3, 2, 0}};

}  // namespace hex_detail

// The corners of one element from anything with x, y, z arrays (a mesh, the
// node arrays), conn its eight node numbers.
template <class Points>
inline void gather_corners(const Points& points, const int* conn, HexCoordinates& c) {
  for (int i = 0; i < 8; ++i) {
    const int n = conn[i];
    c.x[i] = points.x[n];
    c.y[i] = points.y[n];
    c.z[i] = points.z[n];
  }
}

template <class T>
inline void hex_volume_gradient(const HexCoordinatesOf<T>& c, HexGradientOf<T>& g) {
  for (int i = 0; i < 8; ++i) {
    hex_detail::volume_derivative(c.x, c.y, c.z, hex_detail::kNeighbours[i], g.bx[i], g.by[i],
                                  g.bz[i]);
  }
}

template <class T>
inline T hex_volume(const HexCoordinatesOf<T>& c, const HexGradientOf<T>& g) {
  T v{};  // +0 in every lane
  for (int i = 0; i < 8; ++i) v += c.x[i] * g.bx[i] + c.y[i] * g.by[i] + c.z[i] * g.bz[i];
  return v / 3.0;
}

// Σ of the elements' volumes of anything with x, y, z arrays and an 8-node
// connectivity (a mesh): the volume the elements will have.
template <class Mesh>
inline double mesh_volume(const Mesh& mesh) {
  double volume = 0.0;
  for (std::size_t e = 0; e < mesh.connectivity.size() / 8; ++e) {
    HexCoordinates c;
    gather_corners(mesh, &mesh.connectivity[8 * e], c);
    HexGradient g;
    hex_volume_gradient(c, g);
    volume += hex_volume(c, g);
  }
  return volume;
}

// Largest face area, from the diagonals' cross product (exact for planar faces).
template <class T>
inline T hex_largest_face_area(const HexCoordinatesOf<T>& c) {
  T largest{};
  for (const auto& f : kHexFaceCorners) {
    const auto [nx, ny, nz] = quad_diagonal_cross(c.x, c.y, c.z, f);
    largest = lane_max(largest, nx * nx + ny * ny + nz * nz);
  }
  return 0.5 * lane_sqrt(largest);
}

// The four Flanagan-Belytschko hourglass base vectors (ξη, ηζ, ζξ, ξηζ).
inline constexpr double kHourglassBase[4][8] = {{1, -1, 1, -1, 1, -1, 1, -1},
                                                 {1, 1, -1, -1, -1, -1, 1, 1},
                                                 {1, -1, -1, 1, -1, 1, 1, -1},
                                                 {-1, 1, -1, 1, 1, -1, 1, -1}};

}  // namespace crater
