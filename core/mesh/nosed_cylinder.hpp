#pragma once
// A cylinder with a curved nose (ogive, hemisphere, cone), its tip at z = 0
// and its tail at z = length, meshed so that the grid follows the nose.
//
// Topology, seen in a meridional section: the O-grid's square core runs from
// the tail down to z_core; below it a cap block carries the core's square onto
// the tip of the nose; the O-grid's outer ring runs down the whole shank and
// then follows the nose arc from the shoulder to the point M where it meets
// the cap. Core, cap and ring meet on a "diagonal" surface, as the blocks of
// a planar O-grid meet on the diagonals of its square, so no element has two
// faces on the smooth nose and none collapses at the tip.
//
// The surface keeps the body's volume: every ring of nodes sits on the
// area-preserving radius of its polygon (around the axis), and every surface
// node is moved out along the profile's normal by κℓ²/12, the mean gap
// between an arc of curvature κ and its chord of length ℓ (along the arc).
#include "mesh/mesh.hpp"
#include "mesh/nose_profile.hpp"

namespace crater {

struct NoseLayout {
  double core_bottom = 0.0;  // m, z where the square core ends and the cap begins
  double cap_edge = 0.0;     // arc fraction of M, where the cap meets the ring on the surface
  int nose_levels = 0;       // node levels of the ring along the nose (cells)
  int shank_levels = 0;      // cells of the shank, shoulder to tail
};

// How the nose is divided for a mesh of `element_size` with the O-grid's
// `radial_cells` (the cap has as many layers as the ring has cells across it).
NoseLayout nose_layout(const NoseProfile& nose, double length, double element_size, int radial_cells);

// The shortest body (tip to tail) the mesh can be made for: the nose, a
// tenth of a radius of shank, and room for the core behind a blunt nose.
double shortest_nosed_length(const NoseProfile& nose);

// Elements the mesh will have (whole body, or the quarter).
long long nosed_cylinder_element_count(const NoseLayout& layout, int cells_across, int radial_cells, bool quarter);

Mesh make_nosed_cylinder_mesh(const NoseProfile& nose, double length, double element_size, int cells_across,
                              int radial_cells, bool quarter);

}  // namespace crater
