#pragma once
// The element pass over one part (DESIGN §3.2), kernel by kernel. The
// formulation and the hourglass form are chosen once here, never inside an
// element loop: the one-point element runs its material update, stress
// force and hourglass control; the selectively reduced one its eight-point
// update and force, with hourglass control only where an element fell back
// to one point (it has no hourglass modes of its own).
#include <algorithm>
#include <type_traits>

#include "fem/element_kernels.hpp"
#include "fem/nonlocal_damage.hpp"
#include "fem/selective_reduced.hpp"

namespace crater {

// The run's hourglass form over the part (`only`: over the elements it marks).
template <class MaterialModel>
void calc_hourglass_of_run_form(Domain& domain, const Part& part, const MaterialModel& material, double dt,
                                const ElementScratch& scratch, const std::uint8_t* only = nullptr) {
  switch (domain.controls.hourglass) {
    case HourglassKind::stiffness:
      calc_hourglass_for_elems<StiffnessHourglass>(domain, part, dt, scratch, {}, only);
      break;
    case HourglassKind::physical:
      calc_hourglass_for_elems(domain, part, dt, scratch,
                               PhysicalHourglass<MaterialModel>{material, stabilization_moduli(material)}, only);
      break;
    case HourglassKind::viscous:
      calc_hourglass_for_elems<ViscousHourglass>(domain, part, dt, scratch, {}, only);
      break;
  }
}

template <class MaterialModel>
void calc_one_point_stress_and_force(Domain& domain, const Part& part, const MaterialModel& material, double dt,
                                     ElementPassResult& result, ElementScratch& scratch,
                                     const NonlocalNeighbours* nonlocal) {
  calc_material_update_for_elems(domain, part, material, dt, scratch);
  if constexpr (std::is_same_v<MaterialModel, HjcMaterial>)
    if (nonlocal) calc_nonlocal_damage_for_elems(domain, material, *nonlocal, scratch);
  calc_bulk_viscosity_for_elems(domain, part, dt, scratch);
  result.min_stable_dt = calc_stable_dt_for_elems(domain, part, scratch);
  if (domain.controls.hourglass == HourglassKind::viscous) {
    calc_stress_and_viscous_hourglass_for_elems(domain, part, dt, scratch);  // one pass over the corner forces
  } else {
    calc_stress_force_for_elems(domain, part, scratch);
    calc_hourglass_of_run_form(domain, part, material, dt, scratch);
  }
}

template <class MaterialModel>
void calc_selective_reduced_stress_and_force(Domain& domain, const Part& part, const MaterialModel& material,
                                             double dt, ElementPassResult& result, ElementScratch& scratch) {
  calc_selective_reduced_update_for_elems(domain, part, material, dt, scratch);
  calc_bulk_viscosity_for_elems(domain, part, dt, scratch);
  result.min_stable_dt = calc_stable_dt_for_elems(domain, part, scratch);
  calc_selective_reduced_force_for_elems(domain, part, scratch);
  calc_hourglass_of_run_form(domain, part, material, dt, scratch, domain.elements.points.one_point.data());
}

// nonlocal: the part's nonlocal damage neighbours (HJC, one-point elements
// only), or none for a local damage. skip: elements the pass leaves out (the subcycled ones: fem/subcycling), or null.
template <class MaterialModel>
ElementPassResult calc_stress_and_force_for_elems(Domain& domain, const Part& part, const MaterialModel& material,
                                                  double dt, ElementScratch& scratch,
                                                  const NonlocalNeighbours* nonlocal = nullptr,
                                                  const std::uint8_t* skip = nullptr) {
  ElementPassResult result;
  result.first_bad_element = calc_kinematics_for_elems(domain, part, dt, scratch, skip);
  if (domain.controls.formulation == ElementFormulation::selective_reduced)
    calc_selective_reduced_stress_and_force(domain, part, material, dt, result, scratch);
  else
    calc_one_point_stress_and_force(domain, part, material, dt, result, scratch, nonlocal);
  return result;
}

}  // namespace crater
