#include "state/domain.hpp"

namespace crater {

void persist(Archive& a, Domain& d) {
  NodeArrays& n = d.nodes;
  a(n.x, n.y, n.z, n.vx, n.vy, n.vz, n.fx, n.fy, n.fz, n.mass, n.constraint, n.active);
  ElementArrays& e = d.elements;
  a(e.alive, e.volume, e.mass, e.density, e.stress, e.plastic_strain, e.damage, e.volumetric_strain_max,
    e.plastic_volumetric_strain, e.pressure, e.sound_speed, e.damage_strength, e.internal_energy,
    e.hourglass_energy, e.viscous_work, e.deviatoric_work, e.volumetric_work, e.stable_dt, e.hourglass_force, e.corner_fx, e.corner_fy, e.corner_fz);
  GaussPointArrays& g = e.points;
  a(g.stress, g.plastic_strain, g.damage, g.volumetric_strain_max, g.plastic_volumetric_strain, g.one_point);
  a(d.erosion);
}

void allocate_domain(Domain& domain, std::size_t node_count, const std::vector<int>& connectivity) {
  auto& n = domain.nodes;
  for (auto* a : {&n.x, &n.y, &n.z, &n.vx, &n.vy, &n.vz, &n.fx, &n.fy, &n.fz, &n.mass}) {
    a->assign(node_count, 0.0);
  }
  n.constraint.assign(node_count, 0);
  n.active.assign(node_count, 1);
  n.subcycled.assign(node_count, 0);

  auto& e = domain.elements;
  const std::size_t count = connectivity.size() / 8;
  e.connectivity = connectivity;
  e.alive.assign(count, 1);
  for (auto* a : {&e.reference_volume, &e.volume, &e.mass, &e.density, &e.plastic_strain,
                  &e.damage, &e.volumetric_strain_max, &e.plastic_volumetric_strain, &e.pressure,
                  &e.sound_speed, &e.damage_strength, &e.internal_energy, &e.hourglass_energy,
                  &e.viscous_work, &e.deviatoric_work, &e.volumetric_work, &e.stable_dt}) {
    a->assign(count, 0.0);
  }
  for (auto& s : e.stress) s.assign(count, 0.0);
  e.hourglass_force.assign(count * 12, 0.0);
  e.corner_fx.assign(count * 8, 0.0);
  e.corner_fy.assign(count * 8, 0.0);
  e.corner_fz.assign(count * 8, 0.0);

  // Counting sort of corners by node: each node's list is in element order,
  // so the gather sums in the same order on any thread count.
  n.element_offsets.assign(node_count + 1, 0);
  for (int node : connectivity) ++n.element_offsets[node + 1];
  for (std::size_t i = 0; i < node_count; ++i) n.element_offsets[i + 1] += n.element_offsets[i];
  n.element_corners.assign(connectivity.size(), 0);
  std::vector<int> fill(n.element_offsets.begin(), n.element_offsets.end() - 1);
  for (std::size_t c = 0; c < connectivity.size(); ++c) {
    n.element_corners[fill[connectivity[c]]++] = static_cast<int>(c);
  }
}

}  // namespace crater
