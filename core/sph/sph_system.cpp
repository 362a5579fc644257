#include "sph/sph_system.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace crater {

namespace {
constexpr std::size_t kScanBlock = 4096;
}

SphSystem::SphSystem(std::size_t count, SphControls controls) : controls_(controls) {
  particles_.resize(count);
  active_.reserve(count);
}

void SphSystem::activate(std::size_t particle) {
  if (particles_.state[particle] == ParticleState::active) return;
  particles_.state[particle] = ParticleState::active;
  if (active_.empty()) {
    active_lo_[0] = active_hi_[0] = particles_.x[particle];
    active_lo_[1] = active_hi_[1] = particles_.y[particle];
    active_lo_[2] = active_hi_[2] = particles_.z[particle];
    active_h_max_ = particles_.h[particle];
  }
  active_.push_back(static_cast<int>(particle));
  extend_active_box(particle);
}

void SphSystem::persist(Archive& a) {
  ParticleArrays& p = particles_;
  a(p.x, p.y, p.z, p.vx, p.vy, p.vz, p.fx, p.fy, p.fz, p.mass, p.density, p.h, p.h0, p.stress);
  a(p.plastic_strain, p.damage, p.volumetric_strain_max, p.plastic_volumetric_strain, p.pressure,
    p.sound_speed, p.damage_strength, p.internal_energy, p.state, p.element);
  a(active_, bound_participants_);
  SphEntries& e = entries_;
  a(e.source, e.mirror, e.bound, e.real, e.x, e.y, e.z, e.vx, e.vy, e.vz, e.mass, e.density, e.volume, e.h,
    e.sound_speed, e.stress_over_rho2, e.energy_rate, e.scratch);
  a(lists_.offsets, lists_.neighbours, bound_sums_.row);
  a(coupling_energy_, half_dt_velocity_, active_lo_, active_hi_, active_h_max_, particle_steps_,
    time_neighbours_, time_forces_);
}

void SphSystem::extend_active_box(std::size_t a) {
  const double q[3] = {particles_.x[a], particles_.y[a], particles_.z[a]};
  for (int c = 0; c < 3; ++c) {
    active_lo_[c] = std::min(active_lo_[c], q[c]);
    active_hi_[c] = std::max(active_hi_[c], q[c]);
  }
  active_h_max_ = std::max(active_h_max_, particles_.h[a]);
}

bool SphSystem::build_neighbours(std::string& message) {
  const ParticleArrays& p = particles_;
  const double grow = 1.0 + controls_.search_skin;

  // The active particles' bounding box and largest smoothing length.
  double lo[3] = {p.x[active_[0]], p.y[active_[0]], p.z[active_[0]]};
  double hi[3] = {lo[0], lo[1], lo[2]};
  double h_active = 0.0;
  for (const int a : active_) {
    const double q[3] = {p.x[a], p.y[a], p.z[a]};
    if (!std::isfinite(q[0] + q[1] + q[2] + p.h[a]) || !(p.h[a] > 0.0)) {
      std::ostringstream out;
      out << "SPH particle " << a << " (element " << p.element[a]
          << ") has a non-finite position or a non-positive smoothing length " << p.h[a] << " m";
      message = out.str();
      return false;
    }
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], q[c]);
      hi[c] = std::max(hi[c], q[c]);
    }
    h_active = std::max(h_active, p.h[a]);
  }

  // Bound particles that may be within reach of an active one: inside the
  // box grown by the largest possible pair reach. Deterministic
  // compaction: per-block counts, prefix, fill, in particle order.
  const std::size_t count = p.size();
  const std::size_t blocks = (count + kScanBlock - 1) / kScanBlock;
  block_counts_.assign(blocks + 1, 0);
  reached_.resize(count);
  // Active particles scattered through the target (tension erosion) make
  // their bounding box cover nearly every bound particle; a map of the
  // active particles' cells, each with its own largest h, keeps only the
  // bound particles near one. It is a superset test (ReachMap), so it never
  // drops a real pair.
  const double map_cell = 2.0 * h_active * grow;
  const bool mapped = active_map_.reset(lo, hi, map_cell, max_map_cells());
  if (mapped)
    for (const int a : active_) active_map_.add(p.x[a], p.y[a], p.z[a], p.h[a]);
  auto in_reach = [&](std::size_t b) {
    if (p.state[b] != ParticleState::bound) return false;
    const double reach = (h_active + p.h[b]) * grow;
    if (!(p.x[b] > lo[0] - reach && p.x[b] < hi[0] + reach && p.y[b] > lo[1] - reach &&
          p.y[b] < hi[1] + reach && p.z[b] > lo[2] - reach && p.z[b] < hi[2] + reach))
      return false;
    return !mapped || active_map_.reaches(p.x[b], p.y[b], p.z[b], p.h[b], grow);
  };
  const long block_count = static_cast<long>(blocks);
#pragma omp parallel for schedule(static) if (block_count > 1)
  for (long k = 0; k < block_count; ++k) {
    const std::size_t first = static_cast<std::size_t>(k) * kScanBlock;
    const std::size_t last = std::min(count, first + kScanBlock);
    int n = 0;
    for (std::size_t b = first; b < last; ++b) {
      reached_[b] = in_reach(b) ? 1 : 0;
      n += reached_[b];
    }
    block_counts_[k + 1] = n;
  }
  for (std::size_t k = 0; k < blocks; ++k) block_counts_[k + 1] += block_counts_[k];
  candidates_.resize(static_cast<std::size_t>(block_counts_[blocks]));
#pragma omp parallel for schedule(static) if (block_count > 1)
  for (long k = 0; k < block_count; ++k) {
    const std::size_t first = static_cast<std::size_t>(k) * kScanBlock;
    const std::size_t last = std::min(count, first + kScanBlock);
    int slot = block_counts_[k];
    for (std::size_t b = first; b < last; ++b)
      if (reached_[b]) candidates_[slot++] = static_cast<int>(b);
  }

  // A bound particle in reach must carry its element's state (step 4).
  for (const int b : candidates_) {
    if (!(p.density[b] > 0.0) || !(p.h[b] > 0.0) || !(p.mass[b] > 0.0) ||
        !std::isfinite(p.density[b] + p.h[b] + p.mass[b])) {
      std::ostringstream out;
      out << "bound SPH particle " << b << " (element " << p.element[b]
          << ") is within reach of active particles but has mass " << p.mass[b] << " kg, density "
          << p.density[b] << " kg/m^3, smoothing length " << p.h[b] << " m";
      message = out.str();
      return false;
    }
  }

  // Unsorted entries: active particles, bound candidates, then mirror
  // images of both near the symmetry planes.
  unsorted_source_.clear();
  unsorted_mirror_.clear();
  unsorted_bound_.clear();
  for (const int a : active_) add_unsorted(a, 0, 0);
  for (const int b : candidates_) add_unsorted(b, 0, 1);
  const std::size_t reals = unsorted_source_.size();
  if (controls_.symmetry.x || controls_.symmetry.y)
    add_mirror_images(reals, h_active, mapped);
  const std::size_t total = unsorted_source_.size();
  for (auto& c : unsorted_position_) c.resize(total);
  unsorted_h_.resize(total);
  for (std::size_t k = 0; k < total; ++k) {
    const int s = unsorted_source_[k];
    unsorted_h_[k] = p.h[s];
    unsorted_position_[0][k] = (unsorted_mirror_[k] & kMirrorX) ? -p.x[s] : p.x[s];
    unsorted_position_[1][k] = (unsorted_mirror_[k] & kMirrorY) ? -p.y[s] : p.y[s];
    unsorted_position_[2][k] = p.z[s];
  }

  // Cell order, then the sorted entries.
  if (!grid_.sort(unsorted_position_[0].data(), unsorted_position_[1].data(),
                  unsorted_position_[2].data(), unsorted_h_.data(), unsorted_bound_.data(), total, grow,
                  order_, message))
    return false;
  SphEntries& e = entries_;
  e.source.resize(total);
  e.mirror.resize(total);
  e.bound.resize(total);
  e.real.resize(total);
  std::fill(e.energy_rate.begin(), e.energy_rate.end(), 0.0);
  for (auto* v : {&e.x, &e.y, &e.z, &e.vx, &e.vy, &e.vz, &e.mass, &e.density, &e.volume, &e.h,
                  &e.sound_speed, &e.scratch, &e.energy_rate})
    v->resize(total);
  for (auto& v : e.stress_over_rho2) v.resize(total);
  for (std::size_t k = 0; k < total; ++k) {
    const std::size_t u = static_cast<std::size_t>(order_[k]);
    e.source[k] = unsorted_source_[u];
    e.mirror[k] = unsorted_mirror_[u];
    e.bound[k] = unsorted_bound_[u];
    e.real[k] = e.mirror[k] == 0 ? 1 : 0;
  }
  gather_entries(p, e);
  // Only active particles search: each finds every partner, bound ones
  // included; a bound particle's pair forces are summed from its active
  // partners' lists (calc_pair_forces), so it needs no list of its own.
  searches_.resize(total);
  for (std::size_t k = 0; k < total; ++k) searches_[k] = e.real[k] && !e.bound[k];
  grid_.find_neighbours(e.x.data(), e.y.data(), e.z.data(), e.h.data(), e.bound.data(),
                        searches_.data(), total, grow, lists_);
  find_bound_participants();
  return true;
}

void SphSystem::add_unsorted(int particle, std::uint8_t mirror, std::uint8_t bound) {
  unsorted_source_.push_back(particle);
  unsorted_mirror_.push_back(mirror);
  unsorted_bound_.push_back(bound);
}

double SphSystem::max_map_cells() const {
  // Beyond this the maps are refused and the plain box test decides.
  return std::max(8.0 * static_cast<double>(particles_.size()), 4.0e6);
}

void SphSystem::add_mirror_images(std::size_t reals, double h_active, bool mapped) {
  const ParticleArrays& p = particles_;
  const double grow = 1.0 + controls_.search_skin;
  // Only active particles search, so an image is needed only where an
  // active particle can reach it (the active map): a bound particle's pair
  // with an active one's image is the mirror of the active one's pair with
  // the bound one's image, and is summed from that side (calc_pair_forces).
  // This keeps out most images: in the 1400 m/s shot 50.8k of 61.8k were
  // in no list when every particle within the largest h of the plane had
  // one.
  // Which images each real entry gets (bits kMirrorX, kMirrorY and
  // kBothPlanes), in parallel; added in entry order after.
  constexpr std::uint8_t kBothPlanes = 4;
  image_bits_.resize(reals);
  const long real_count = static_cast<long>(reals);
#pragma omp parallel for schedule(static) if (real_count > kParallelCopyThreshold)
  for (long k = 0; k < real_count; ++k) {
    const int s = unsorted_source_[static_cast<std::size_t>(k)];
    // No active partner (x_j ≥ 0) can reach an image farther than this
    // from it: |M(s) − j| ≥ x_s + x_j ≥ x_s. Inflated by 1e-9, as the cell
    // scan is, so that rounding never drops an image the scan would find;
    // the map's test is inflated alike.
    const double reach = (p.h[s] + h_active) * grow * (1.0 + 1e-9);
    auto reached = [&](double x, double y) { return !mapped || active_map_.reaches(x, y, p.z[s], p.h[s], grow); };
    const bool near_x = controls_.symmetry.x && p.x[s] < reach;
    const bool near_y = controls_.symmetry.y && p.y[s] < reach;
    std::uint8_t bits = 0;
    if (near_x && reached(-p.x[s], p.y[s])) bits |= kMirrorX;
    if (near_y && reached(p.x[s], -p.y[s])) bits |= kMirrorY;
    if (near_x && near_y && reached(-p.x[s], -p.y[s])) bits |= kBothPlanes;
    image_bits_[static_cast<std::size_t>(k)] = bits;
  }
  for (std::size_t k = 0; k < reals; ++k) {
    const std::uint8_t bits = image_bits_[k];
    if (!bits) continue;
    const int s = unsorted_source_[k];
    const std::uint8_t bound = unsorted_bound_[k];
    if (bits & kMirrorX) add_unsorted(s, kMirrorX, bound);
    if (bits & kMirrorY) add_unsorted(s, kMirrorY, bound);
    if (bits & kBothPlanes) add_unsorted(s, kMirrorX | kMirrorY, bound);
  }
}

void SphSystem::find_bound_participants() {
  const SphEntries& e = entries_;
  const std::size_t total = e.size();
  // The row each bound partner feeds: its real entry's (an image feeds its
  // source's); the scratch row `total` for an active one.
  entry_of_.resize(particles_.size());
  for (std::size_t k = 0; k < total; ++k)
    if (e.real[k]) entry_of_[static_cast<std::size_t>(e.source[k])] = static_cast<int>(k);
  std::vector<int>& row = bound_sums_.row;
  row.resize(total);
  for (std::size_t k = 0; k < total; ++k)
    row[k] = e.bound[k] ? entry_of_[static_cast<std::size_t>(e.source[k])] : static_cast<int>(total);
  // A bound particle takes part when some active list holds it or its
  // image. Every partner's row is marked, the scratch one too: no branch on
  // the (unpredictable) kind of each partner. The marks are the same
  // whichever thread sets them.
  partnered_.assign(total + 1, 0);
  const long count = static_cast<long>(total);
#pragma omp parallel for schedule(dynamic, 256) if (count > kParallelThreshold)
  for (long a = 0; a < count; ++a) {
    if (!searches_[static_cast<std::size_t>(a)]) continue;
    for (int k = lists_.begin(static_cast<std::size_t>(a)); k < lists_.end(static_cast<std::size_t>(a)); ++k) {
      const std::size_t j = static_cast<std::size_t>(lists_.neighbours[static_cast<std::size_t>(k)]);
      std::atomic_ref<std::uint8_t>(partnered_[static_cast<std::size_t>(row[j])]).store(1, std::memory_order_relaxed);
    }
  }
  bound_participants_.clear();
  for (std::size_t k = 0; k < total; ++k)
    if (e.real[k] && e.bound[k] && partnered_[k]) bound_participants_.push_back(e.source[k]);
}

void SphSystem::add_pair_forces() {
  if (active_.empty() || entries_.size() == 0) return;
  const double start = omp_get_wtime();
  // Between the neighbour search (step 5) and these forces only the active
  // particles' state changed: the bound ones were written before the search
  // (SphCoupling::update), and the node update that moves them comes after.
  // Bound entries are most of the entries (38k of 64k, against 7k active, at
  // the end of the default shot: tests/benchmark/sph_entries), so they are
  // not gathered again.
  gather_entries(particles_, entries_, /*active_only=*/true);
  calc_pair_forces(entries_, lists_, controls_, bound_sums_, particles_);
  time_forces_ += omp_get_wtime() - start;
}

long SphSystem::integrate_active(double dt_velocity, double dt_position) {
  if (active_.empty()) return -1;
  const double start = omp_get_wtime();
  ParticleArrays& p = particles_;
  const long count = static_cast<long>(active_.size());
  const bool mirror_x = controls_.symmetry.x, mirror_y = controls_.symmetry.y;
  long first_bad = std::numeric_limits<long>::max();
#pragma omp parallel for schedule(static) reduction(min : first_bad) if (count > kParallelCopyThreshold)
  for (long k = 0; k < count; ++k) {
    const std::size_t a = static_cast<std::size_t>(active_[k]);
    const double inv_mass = 1.0 / p.mass[a];
    double vx = p.vx[a] + dt_velocity * p.fx[a] * inv_mass;
    double vy = p.vy[a] + dt_velocity * p.fy[a] * inv_mass;
    const double vz = p.vz[a] + dt_velocity * p.fz[a] * inv_mass;
    double x = p.x[a] + dt_position * vx;
    double y = p.y[a] + dt_position * vy;
    if (mirror_x && x < 0.0) {
      x = -x;
      vx = -vx;
    }
    if (mirror_y && y < 0.0) {
      y = -y;
      vy = -vy;
    }
    p.vx[a] = vx;
    p.vy[a] = vy;
    p.vz[a] = vz;
    p.x[a] = x;
    p.y[a] = y;
    p.z[a] += dt_position * vz;
    p.fx[a] = p.fy[a] = p.fz[a] = 0.0;
    if (!std::isfinite(vx + vy + vz + x + y + p.z[a])) first_bad = std::min(first_bad, static_cast<long>(a));
  }
  for (const int b : bound_participants_) p.fx[b] = p.fy[b] = p.fz[b] = 0.0;
  // The box at x_{n+1} for within_reach_of_active (activations extend it).
  const std::size_t first = static_cast<std::size_t>(active_[0]);
  active_lo_[0] = active_hi_[0] = p.x[first];
  active_lo_[1] = active_hi_[1] = p.y[first];
  active_lo_[2] = active_hi_[2] = p.z[first];
  active_h_max_ = 0.0;
  for (const int a : active_) extend_active_box(static_cast<std::size_t>(a));
  book_force_energy(0.5 * dt_velocity);
  half_dt_velocity_ = 0.5 * dt_velocity;
  time_forces_ += omp_get_wtime() - start;
  return first_bad == std::numeric_limits<long>::max() ? -1 : first_bad;
}

void SphSystem::book_force_energy(double half_dt_velocity) {
  SphEntries& e = entries_;
  ParticleArrays& p = particles_;
  const long count = static_cast<long>(e.size());
#pragma omp parallel for schedule(static) if (count > kParallelCopyThreshold)
  for (long k = 0; k < count; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    const double energy = half_dt_velocity * e.mass[i] * e.energy_rate[i];
    e.scratch[i] = 0.0;
    if (!e.real[i]) continue;
    if (e.bound[i]) e.scratch[i] = energy;
    else p.internal_energy[e.source[i]] += energy;
    e.energy_rate[i] = 0.0;  // booked once
  }
  coupling_energy_ += block_sum(e.size(), [&](std::size_t i) { return e.scratch[i]; }, partials_);
}

double SphSystem::active_mass() const {
  const ParticleArrays& p = particles_;
  return block_sum(active_.size(), [&](std::size_t k) { return p.mass[active_[k]]; }, partials_);
}

double SphSystem::active_kinetic_energy() const {
  const ParticleArrays& p = particles_;
  return block_sum(
      active_.size(),
      [&](std::size_t k) {
        const std::size_t a = static_cast<std::size_t>(active_[k]);
        return 0.5 * p.mass[a] * (p.vx[a] * p.vx[a] + p.vy[a] * p.vy[a] + p.vz[a] * p.vz[a]);
      },
      partials_);
}

double SphSystem::active_internal_energy() const {
  const ParticleArrays& p = particles_;
  return block_sum(active_.size(), [&](std::size_t k) { return p.internal_energy[active_[k]]; },
                   partials_);
}

std::string SphSystem::describe_bad_particle(long particle) const {
  const ParticleArrays& p = particles_;
  const std::size_t a = static_cast<std::size_t>(particle);
  const double speed = std::sqrt(p.vx[a] * p.vx[a] + p.vy[a] * p.vy[a] + p.vz[a] * p.vz[a]);
  char text[512];
  std::snprintf(text, sizeof text,
                "non-finite or non-positive state of SPH particle %ld (element %d): density %.6g kg/m^3, "
                "h %.6g m (h0 %.6g), pressure %.6g Pa, damage %.3g, speed %.6g m/s at (%.6g, %.6g, %.6g) m",
                particle, p.element[a], p.density[a], p.h[a], p.h0[a], p.pressure[a], p.damage[a], speed, p.x[a],
                p.y[a], p.z[a]);
  return text;
}

}  // namespace crater
