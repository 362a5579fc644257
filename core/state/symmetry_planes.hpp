#pragma once
// Symmetry planes: which nodes are held, and the one description of the
// model's mirror planes that the scene, the contacts and SPH all read.
#include <cstdint>

namespace crater {

// Bit mask of velocity components held at their current value: zero on
// symmetry planes, a prescribed velocity where a test drives the boundary.
enum NodeConstraint : std::uint8_t { kFixX = 1, kFixY = 2, kFixZ = 4 };

// The model's mirror planes (x = 0 and y = 0 for a quarter model): the one
// description of symmetry. The scene holds the nodes on them normal to the
// plane, the contact treats faces lying in them as mirrors rather than
// surfaces, SPH reflects particles in them, and every extensive output is
// multiplied by factor().
struct SymmetryPlanes {
  bool x = false, y = false;
  static SymmetryPlanes quarter() { return {true, true}; }
  double factor() const { return (x ? 2.0 : 1.0) * (y ? 2.0 : 1.0); }
  std::uint8_t constraint_bits() const {
    return static_cast<std::uint8_t>((x ? kFixX : 0) | (y ? kFixY : 0));
  }
};

}  // namespace crater
