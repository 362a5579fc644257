#pragma once
// The faces of a hexahedron in the node order of core/mesh, and the one
// area rule for a quadrilateral face. The element's characteristic length,
// the contact surfaces and the particle contact all read faces from here.
#include <array>
#include <type_traits>

namespace crater {

// Corners of the six faces, counter-clockwise seen from outside, so that
// x_ξ × x_η (and the diagonal cross product below) points out.
inline constexpr int kHexFaceCorners[6][4] = {
    {0, 3, 2, 1},  // bottom, −ζ
    {4, 5, 6, 7},  // top, +ζ
    {0, 1, 5, 4},  // −η
    {1, 2, 6, 5},  // +ξ
    {2, 3, 7, 6},  // +η
    {3, 0, 4, 7},  // −ξ
};

// (x₂ − x₀) × (x₃ − x₁) for the corners q of a face: twice its area
// vector, exact for a planar quadrilateral and the mean plane's for a
// warped one. x, y, z are indexed by the corner ids (element-local or
// global node numbers).
template <class Coordinates, class Index>
inline auto quad_diagonal_cross(const Coordinates& x, const Coordinates& y, const Coordinates& z, const Index* q) {
  using Value = std::remove_cvref_t<decltype(x[q[0]])>;  // double, or Lanes of several quads
  const Value ax = x[q[2]] - x[q[0]], ay = y[q[2]] - y[q[0]], az = z[q[2]] - z[q[0]];
  const Value bx = x[q[3]] - x[q[1]], by = y[q[3]] - y[q[1]], bz = z[q[3]] - z[q[1]];
  return std::array<Value, 3>{ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx};
}

}  // namespace crater
