#include "mesh/nosed_cylinder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace crater {

namespace {

constexpr double kQuarterTurn = std::numbers::pi / 2.0, kEighthTurn = std::numbers::pi / 4.0;
// The core's corner lies at 0.6 R (as in the flat O-grid); the cap reaches
// out to where the nose is 0.75 R wide.
constexpr double kCoreCornerFraction = 0.6, kCapEdgeFraction = 0.75;

struct Point {
  double x, y, z;
};

Point blend(const Point& a, const Point& b, double w) {
  // (1 − w) a + w b: exactly a at w = 0 and exactly b at w = 1, so that the
  // blocks compute their shared nodes bit for bit alike.
  return {(1.0 - w) * a.x + w * b.x, (1.0 - w) * a.y + w * b.y, (1.0 - w) * a.z + w * b.z};
}

// Hexahedra with merged nodes, built block by block.
class HexBuilder {
 public:
  explicit HexBuilder(double tolerance) : tolerance_(tolerance) {}

  // A structured block of n1 × n2 × n3 cells from node(a, b, c).
  template <typename NodeAt>
  void add_block(int n1, int n2, int n3, NodeAt node_at, double sx, double sy) {
    std::vector<int> ids(static_cast<std::size_t>(n1 + 1) * (n2 + 1) * (n3 + 1));
    auto id = [&](int a, int b, int c) -> int& { return ids[(static_cast<std::size_t>(c) * (n2 + 1) + b) * (n1 + 1) + a]; };
    for (int c = 0; c <= n3; ++c)
      for (int b = 0; b <= n2; ++b)
        for (int a = 0; a <= n1; ++a) {
          const Point p = node_at(a, b, c);
          id(a, b, c) = node(sx * p.x, sy * p.y, p.z);
        }
    for (int c = 0; c < n3; ++c)
      for (int b = 0; b < n2; ++b)
        for (int a = 0; a < n1; ++a)
          add_element({id(a, b, c), id(a + 1, b, c), id(a + 1, b + 1, c), id(a, b + 1, c), id(a, b, c + 1),
                       id(a + 1, b, c + 1), id(a + 1, b + 1, c + 1), id(a, b + 1, c + 1)});
  }

  Mesh take() { return std::move(mesh_); }

 private:
  int node(double x, double y, double z) {
    const auto key = std::make_tuple(std::llround(x / tolerance_), std::llround(y / tolerance_),
                                     std::llround(z / tolerance_));
    const auto found = index_.find(key);
    if (found != index_.end()) return found->second;
    return index_[key] = mesh_.add_node(x, y, z);
  }

  // Orientation from the Jacobian at the centre: mirrored or downward blocks
  // come out inverted and are turned over.
  void add_element(std::array<int, 8> n) {
    auto at = [&](int i) { return Point{mesh_.x[n[i]], mesh_.y[n[i]], mesh_.z[n[i]]}; };
    auto diff = [&](std::array<int, 4> plus, std::array<int, 4> minus) {
      Point d{0, 0, 0};
      for (int k = 0; k < 4; ++k) {
        const Point p = at(plus[k]), m = at(minus[k]);
        d = {d.x + p.x - m.x, d.y + p.y - m.y, d.z + p.z - m.z};
      }
      return d;
    };
    const Point a = diff({1, 2, 5, 6}, {0, 3, 4, 7}), b = diff({2, 3, 6, 7}, {0, 1, 4, 5}),
                c = diff({4, 5, 6, 7}, {0, 1, 2, 3});
    const double jacobian = a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) + a.z * (b.x * c.y - b.y * c.x);
    if (jacobian < 0.0) {
      std::swap(n[1], n[3]);
      std::swap(n[5], n[7]);
    }
    mesh_.add_element(n);
  }

  double tolerance_;
  std::map<std::tuple<long long, long long, long long>, int> index_;
  Mesh mesh_;
};

// The surface nodes of the nose, from the tip (index 0) through the cap's
// rings (to index `cells_across`, the point M) and the ring's nose levels to
// the shoulder: their meridional positions, moved out by κℓ²/12.
std::vector<NosePoint> surface_nodes(const NoseProfile& nose, const NoseLayout& layout, int cells_across) {
  std::vector<double> u;
  for (int l = 0; l <= cells_across; ++l) u.push_back(layout.cap_edge * l / cells_across);
  for (int k = 1; k <= layout.nose_levels; ++k)
    u.push_back(layout.cap_edge + (1.0 - layout.cap_edge) * k / layout.nose_levels);
  const double arc = [&] {
    double sum = 0.0;
    const int steps = 1000;
    for (int i = 0; i < steps; ++i) {
      const NosePoint a = nose.point(static_cast<double>(i) / steps), b = nose.point(static_cast<double>(i + 1) / steps);
      sum += std::hypot(b.r - a.r, b.z - a.z);
    }
    return sum;
  }();
  const double kappa = nose.curvature();
  const bool smooth_tip = nose.normal(0.0).r < 1e-9;  // the hemisphere's tip: curved across the axis
  std::vector<NosePoint> out;
  for (std::size_t j = 0; j < u.size(); ++j) {
    NosePoint p = nose.point(u[j]);
    const double before = j > 0 ? (u[j] - u[j - 1]) * arc : 0.0;
    const double after = j + 1 < u.size() ? (u[j + 1] - u[j]) * arc : 0.0;
    double offset = 0.0;
    if (j == 0) offset = smooth_tip ? kappa * after * after / 12.0 : 0.0;  // a sharp tip stays on the axis
    else if (j + 1 < u.size()) offset = kappa * (before * before + after * after) / 24.0;
    // The shoulder stays on the shank's radius (offset 0).
    const NosePoint n = nose.normal(u[j]);
    if (j == 0) p = {0.0, p.z - offset};
    else p = {p.r + offset * n.r, p.z + offset * n.z};
    out.push_back(p);
  }
  return out;
}

}  // namespace

NoseLayout nose_layout(const NoseProfile& nose, double length, double element_size, int radial_cells) {
  (void)radial_cells;
  NoseLayout layout;
  const double R = nose.radius(), Ln = nose.length();
  // M, where the cap meets the ring on the surface, lies outside the core's
  // corner (0.6 R) with room to spare; the core's bottom lies on the 45° line
  // up and in from M, as the blocks of a planar O-grid meet on the 45°
  // diagonals of its square, so that no block has a flat corner there.
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (nose.point(mid).r < kCapEdgeFraction * R ? lo : hi) = mid;
  }
  layout.cap_edge = 0.5 * (lo + hi);
  const NosePoint m = nose.point(layout.cap_edge);
  const double core_edge = 0.5 * (1.0 + std::numbers::sqrt2) * kCoreCornerFraction * R / std::numbers::sqrt2;
  layout.core_bottom = m.z + (m.r - core_edge);
  double arc = 0.0;  // M to the shoulder, along the nose
  const int steps = 200;
  for (int i = 0; i < steps; ++i) {
    const NosePoint p0 = nose.point(layout.cap_edge + (1.0 - layout.cap_edge) * i / steps);
    const NosePoint p1 = nose.point(layout.cap_edge + (1.0 - layout.cap_edge) * (i + 1) / steps);
    arc += std::hypot(p1.r - p0.r, p1.z - p0.z);
  }
  layout.nose_levels = std::max(1, static_cast<int>(std::lround(arc / element_size)));
  const double shank = length - Ln;
  layout.shank_levels = shank > 0.0 ? std::max(1, static_cast<int>(std::lround(shank / element_size))) : 0;
  return layout;
}

double shortest_nosed_length(const NoseProfile& nose) {
  // A tenth of a radius of shank, and a quarter radius of core above the
  // core's bottom (which lies up to 0.24 R above a blunt nose's shoulder).
  // The layout's core bottom does not depend on the element size.
  const double core_bottom = nose_layout(nose, nose.length() + nose.radius(), nose.radius(), 1).core_bottom;
  return std::max(nose.length() + 0.1 * nose.radius(), core_bottom + 0.25 * nose.radius());
}

long long nosed_cylinder_element_count(const NoseLayout& layout, int cells_across, int radial_cells, bool quarter) {
  const long long levels = layout.nose_levels + layout.shank_levels;
  const long long per_quarter = static_cast<long long>(cells_across) * cells_across * (levels + radial_cells) +
                                2LL * cells_across * radial_cells * levels;
  return quarter ? per_quarter : 4 * per_quarter;
}

Mesh make_nosed_cylinder_mesh(const NoseProfile& nose, double length, double element_size, int cells_across,
                              int radial_cells, bool quarter) {
  if (nose.is_flat() || cells_across < 1 || radial_cells < 1 || !(length >= shortest_nosed_length(nose))) {
    throw std::invalid_argument("nosed cylinder mesh needs a curved nose, a shank and cells in each direction");
  }
  const NoseLayout layout = nose_layout(nose, length, element_size, radial_cells);
  const std::vector<NosePoint> surface = surface_nodes(nose, layout, cells_across);
  const double R = nose.radius(), Ln = nose.length();
  const double a = kCoreCornerFraction * R / std::numbers::sqrt2;  // the core's half-width
  const int levels = layout.nose_levels + layout.shank_levels;
  const double rim = area_preserving_rim_radius(1.0, 8 * cells_across);

  // The core's levels, uniform from its bottom to the tail; the ring's outer
  // nodes step along the nose and then the shank, so the ring's cells lean a
  // little where the two differ.
  auto level_z = [&](int k) {
    const double w = static_cast<double>(k) / levels;
    return (1.0 - w) * layout.core_bottom + w * length;
  };
  auto shank_z = [&](int k) {
    const double w = static_cast<double>(k - layout.nose_levels) / layout.shank_levels;
    return (1.0 - w) * Ln + w * length;
  };
  // Surface node j in direction θ, on its ring's area-preserving radius (a
  // ring of the cap's l-th square has 8 l segments around the axis).
  auto on_surface = [&](int j, double theta, int segments) {
    const double r = area_preserving_rim_radius(1.0, segments) * surface[j].r;
    return Point{r * std::cos(theta), r * std::sin(theta), surface[j].z};
  };
  // The ring's outer node at level k: on the nose, then on the shank.
  auto outer = [&](int k, double theta) {
    if (k <= layout.nose_levels) return on_surface(cells_across + k, theta, 8 * cells_across);
    return Point{rim * R * std::cos(theta), rim * R * std::sin(theta), shank_z(k)};
  };
  auto core_xy = [&](int i) { return a * (static_cast<double>(i) / cells_across); };

  HexBuilder builder(R * 1e-9);
  const int quadrants = quarter ? 1 : 4;
  for (int q = 0; q < quadrants; ++q) {
    const double sx = (q == 1 || q == 2) ? -1.0 : 1.0, sy = (q == 2 || q == 3) ? -1.0 : 1.0;
    // Core prism, from z_core to the tail.
    builder.add_block(cells_across, cells_across, levels,
                      [&](int i, int j, int k) { return Point{core_xy(i), core_xy(j), level_z(k)}; }, sx, sy);
    // Cap: the core's bottom square carried onto the tip of the nose.
    builder.add_block(
        cells_across, cells_across, radial_cells,
        [&](int i, int j, int m) {
          const Point top{core_xy(i), core_xy(j), layout.core_bottom};
          const int l = std::max(i, j);
          Point tip;
          if (l == 0) tip = Point{0.0, 0.0, surface[0].z};
          else {
            const double theta = i >= j ? (static_cast<double>(j) / l) * kEighthTurn
                                        : kQuarterTurn - (static_cast<double>(i) / l) * kEighthTurn;
            tip = on_surface(l, theta, 8 * l);
          }
          return blend(top, tip, static_cast<double>(m) / radial_cells);
        },
        sx, sy);
    // Ring, right of the core (edge x = a) and above it (edge y = a).
    builder.add_block(
        radial_cells, cells_across, levels,
        [&](int s, int t, int k) {
          const double w = static_cast<double>(t) / cells_across;
          const Point inner{a, a * w, level_z(k)};
          return blend(inner, outer(k, w * kEighthTurn), static_cast<double>(s) / radial_cells);
        },
        sx, sy);
    builder.add_block(
        radial_cells, cells_across, levels,
        [&](int s, int t, int k) {
          const double w = static_cast<double>(t) / cells_across;
          const Point inner{a * w, a, level_z(k)};
          return blend(inner, outer(k, kQuarterTurn - w * kEighthTurn), static_cast<double>(s) / radial_cells);
        },
        sx, sy);
  }
  return builder.take();
}

}  // namespace crater
