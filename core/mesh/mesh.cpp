#include "mesh/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <tuple>

namespace crater {

int Mesh::add_node(double px, double py, double pz) {
  x.push_back(px);
  y.push_back(py);
  z.push_back(pz);
  return static_cast<int>(x.size() - 1);
}

void Mesh::add_element(const std::array<int, 8>& nodes) {
  connectivity.insert(connectivity.end(), nodes.begin(), nodes.end());
}

void Mesh::append(const Mesh& other) {
  const int offset = static_cast<int>(node_count());
  x.insert(x.end(), other.x.begin(), other.x.end());
  y.insert(y.end(), other.y.begin(), other.y.end());
  z.insert(z.end(), other.z.begin(), other.z.end());
  for (int n : other.connectivity) connectivity.push_back(n + offset);
}

void Mesh::translate(double dx, double dy, double dz) {
  for (auto& v : x) v += dx;
  for (auto& v : y) v += dy;
  for (auto& v : z) v += dz;
}

void Mesh::rotate_about_y(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (std::size_t n = 0; n < node_count(); ++n) {
    const double px = x[n], pz = z[n];
    x[n] = px * c - pz * s;
    z[n] = px * s + pz * c;
  }
}

Mesh half_with_positive_y(const Mesh& mesh, double tolerance) {
  Mesh half;
  std::vector<int> renumbered(mesh.node_count(), -1);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const int* nodes = &mesh.connectivity[8 * e];
    double centre = 0.0;
    for (int i = 0; i < 8; ++i) centre += mesh.y[nodes[i]];
    if (!(centre > 0.0)) continue;
    std::array<int, 8> kept;
    for (int i = 0; i < 8; ++i) {
      int& n = renumbered[nodes[i]];
      if (n < 0) {
        const double y = std::abs(mesh.y[nodes[i]]) <= tolerance ? 0.0 : mesh.y[nodes[i]];
        n = half.add_node(mesh.x[nodes[i]], y, mesh.z[nodes[i]]);
      }
      kept[i] = n;
    }
    half.add_element(kept);
  }
  return half;
}

std::vector<double> uniform_axis(double from, double to, int cells) {
  std::vector<double> axis(static_cast<std::size_t>(cells) + 1);
  for (int i = 0; i <= cells; ++i) axis[i] = from + (to - from) * i / cells;
  return axis;
}

std::vector<double> graded_axis(double length, double uniform_extent, double size, double growth) {
  std::vector<double> axis{0.0};
  const int uniform_cells = std::max(1, static_cast<int>(std::lround(std::min(uniform_extent, length) / size)));
  const double uniform_end = std::min(length, uniform_cells * size);
  for (int i = 1; i <= uniform_cells; ++i) axis.push_back(uniform_end * i / uniform_cells);
  if (length - uniform_end <= 1e-12 * length) {
    axis.back() = length;
    return axis;
  }
  // Smallest number of cells whose geometric growth (ratio <= growth) spans
  // the rest; the ratio is then solved so the sizes sum exactly.
  const double rest = length - uniform_end;
  int cells = 1;
  auto span = [&](double ratio, int n) {
    return std::abs(ratio - 1.0) < 1e-12 ? size * n : size * ratio * (std::pow(ratio, n) - 1.0) / (ratio - 1.0);
  };
  while (span(growth, cells) < rest) ++cells;
  double lo = 1.0, hi = growth;
  if (span(1.0, cells) > rest) {  // fewer, uniform-size cells suffice
    for (int i = 1; i <= cells; ++i) axis.push_back(uniform_end + rest * i / cells);
    return axis;
  }
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (span(mid, cells) < rest ? lo : hi) = mid;
  }
  double position = uniform_end, cell = size;
  for (int i = 1; i < cells; ++i) {
    cell *= lo;
    position += cell;
    axis.push_back(position);
  }
  axis.push_back(length);
  return axis;
}

Mesh make_box_mesh(const std::vector<double>& xs, const std::vector<double>& ys,
                   const std::vector<double>& zs) {
  Mesh mesh;
  const int nx = static_cast<int>(xs.size()), ny = static_cast<int>(ys.size()),
            nz = static_cast<int>(zs.size());
  mesh.x.reserve(static_cast<std::size_t>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) mesh.add_node(xs[i], ys[j], zs[k]);
  auto id = [&](int i, int j, int k) { return (k * ny + j) * nx + i; };
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i)
        mesh.add_element({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
                          id(i, j + 1, k + 1)});
  return mesh;
}

namespace {

// A planar quadrilateral mesh (counter-clockwise quads) with merged nodes.
struct QuadMesh {
  std::vector<double> x, y;
  std::vector<std::array<int, 4>> quads;
  std::map<std::pair<long long, long long>, int> index;
  double tolerance;

  int node(double px, double py) {
    const auto key = std::make_pair(std::llround(px / tolerance), std::llround(py / tolerance));
    const auto found = index.find(key);
    if (found != index.end()) return found->second;
    x.push_back(px);
    y.push_back(py);
    return index[key] = static_cast<int>(x.size() - 1);
  }
};

// Adds a structured block of quads between four corner curves given as a
// map (s, t) in [0,1]^2 -> (x, y).
template <typename Map>
void add_quad_block(QuadMesh& mesh, int ns, int nt, Map map, bool mirror_x, bool mirror_y) {
  std::vector<int> ids(static_cast<std::size_t>(ns + 1) * (nt + 1));
  for (int j = 0; j <= nt; ++j)
    for (int i = 0; i <= ns; ++i) {
      auto [px, py] = map(static_cast<double>(i) / ns, static_cast<double>(j) / nt);
      ids[j * (ns + 1) + i] = mesh.node(mirror_x ? -px : px, mirror_y ? -py : py);
    }
  for (int j = 0; j < nt; ++j)
    for (int i = 0; i < ns; ++i) {
      std::array<int, 4> q{ids[j * (ns + 1) + i], ids[j * (ns + 1) + i + 1],
                           ids[(j + 1) * (ns + 1) + i + 1], ids[(j + 1) * (ns + 1) + i]};
      // Orientation from the signed area: mirrored blocks come out clockwise.
      double area = 0.0;
      for (int a = 0; a < 4; ++a) {
        const int b = (a + 1) % 4;
        area += mesh.x[q[a]] * mesh.y[q[b]] - mesh.x[q[b]] * mesh.y[q[a]];
      }
      if (area < 0.0) std::swap(q[1], q[3]);
      mesh.quads.push_back(q);
    }
}

}  // namespace

double area_preserving_rim_radius(double radius, int segments) {
  // A regular N-gon of circumradius ρ has area (N/2) ρ² sin(2π/N); equal to
  // π r² when ρ = r √(2π / (N sin(2π/N))). Nodes on the circle itself would
  // make the section, hence the mass and the frontal area, (2π/N)²/6 too small
  // (2.6% for the default FSP's 16 rim segments).
  const double n = static_cast<double>(segments);
  return radius * std::sqrt(2.0 * std::numbers::pi / (n * std::sin(2.0 * std::numbers::pi / n)));
}

Mesh make_cylinder_mesh(double radius, const std::vector<double>& zs, int cells_across,
                        int radial_cells, bool quarter) {
  if (cells_across < 1 || radial_cells < 1 || zs.size() < 2) {
    throw std::invalid_argument("cylinder mesh needs at least one cell in each direction");
  }
  QuadMesh plane;
  plane.tolerance = radius * 1e-9;
  // Core square of half-width a; its corner sits at 0.6 R on the diagonal,
  // which keeps the outer cells close to square.
  const double a = 0.6 * radius / std::numbers::sqrt2;
  const double rim = area_preserving_rim_radius(radius, 8 * cells_across);
  auto core = [a](double s, double t) { return std::pair{a * s, a * t}; };
  // Outer block from the core edge x = a (t along y) to the arc 0..45°.
  auto outer_right = [a, rim](double s, double t) {
    const double theta = t * std::numbers::pi / 4.0;
    const double inner_x = a, inner_y = a * t;
    return std::pair{inner_x + s * (rim * std::cos(theta) - inner_x),
                     inner_y + s * (rim * std::sin(theta) - inner_y)};
  };
  auto outer_top = [a, rim](double s, double t) {
    const double theta = std::numbers::pi / 2.0 - t * std::numbers::pi / 4.0;
    const double inner_x = a * t, inner_y = a;
    return std::pair{inner_x + s * (rim * std::cos(theta) - inner_x),
                     inner_y + s * (rim * std::sin(theta) - inner_y)};
  };
  const int quadrants = quarter ? 1 : 4;
  for (int q = 0; q < quadrants; ++q) {
    const bool mx = (q == 1 || q == 2), my = (q == 2 || q == 3);
    add_quad_block(plane, cells_across, cells_across, core, mx, my);
    add_quad_block(plane, radial_cells, cells_across, outer_right, mx, my);
    add_quad_block(plane, radial_cells, cells_across, outer_top, mx, my);
  }
  // Extrude the plane mesh through the z levels.
  Mesh mesh;
  const int per_layer = static_cast<int>(plane.x.size());
  for (double z : zs)
    for (int n = 0; n < per_layer; ++n) mesh.add_node(plane.x[n], plane.y[n], z);
  for (std::size_t k = 0; k + 1 < zs.size(); ++k) {
    const int lo = static_cast<int>(k) * per_layer, hi = lo + per_layer;
    for (const auto& quad : plane.quads)
      mesh.add_element({lo + quad[0], lo + quad[1], lo + quad[2], lo + quad[3], hi + quad[0],
                        hi + quad[1], hi + quad[2], hi + quad[3]});
  }
  return mesh;
}

}  // namespace crater
