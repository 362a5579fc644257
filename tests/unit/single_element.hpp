#pragma once
// One hexahedron, alone in a Domain, for the element tests.
#include <random>

#include "fem/hex_geometry.hpp"
#include "scene/model.hpp"

namespace crater::testing {

// A cube of the given side with a corner at the origin, in the corner order
// of the element.
inline HexCoordinates cube(double side) {
  const double corners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  HexCoordinates c;
  for (int i = 0; i < 8; ++i) {
    c.x[i] = side * corners[i][0];
    c.y[i] = side * corners[i][1];
    c.z[i] = side * corners[i][2];
  }
  return c;
}

// A unit cube with every node moved randomly by up to 20% of its size.
inline HexCoordinates distorted_hex(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  HexCoordinates c = cube(1.0);
  for (int i = 0; i < 8; ++i) {
    c.x[i] += jitter(rng);
    c.y[i] += jitter(rng);
    c.z[i] += jitter(rng);
  }
  return c;
}

// One element in a Domain, for driving the element pass directly.
inline Domain single_element_domain(const HexCoordinates& c, const Material& material) {
  BodyMesh body;
  for (int i = 0; i < 8; ++i) body.mesh.add_node(c.x[i], c.y[i], c.z[i]);
  body.mesh.add_element({0, 1, 2, 3, 4, 5, 6, 7});
  body.material = material;
  Domain d;
  assemble_domain(d, {body}, SymmetryPlanes{});
  return d;
}

}  // namespace crater::testing
