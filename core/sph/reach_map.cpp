#include "sph/reach_map.hpp"

#include <algorithm>
#include <cmath>

namespace crater {

bool ReachMap::reset(const double* lo, const double* hi, double cell, double max_cells) {
  cells_.clear();
  h_max_ = 0.0;
  if (!(cell > 0.0)) return false;
  double count = 1.0;
  for (int a = 0; a < 3; ++a) {
    origin_[a] = lo[a];
    const double span = std::floor((hi[a] - lo[a]) / cell) + 1.0;
    if (!(span <= max_cells)) return false;
    dims_[a] = static_cast<long>(span);
    count *= span;
  }
  if (!(count <= max_cells)) return false;
  inverse_cell_ = 1.0 / cell;
  slot_.assign(static_cast<std::size_t>(count), -1);
  return true;
}

long ReachMap::index_of(double q, int axis) const {
  return static_cast<long>(std::floor((q - origin_[axis]) * inverse_cell_));
}

void ReachMap::add(double x, double y, double z, double h) {
  const double q[3] = {x, y, z};
  long index[3];
  for (int a = 0; a < 3; ++a) index[a] = std::clamp(index_of(q[a], a), 0L, dims_[a] - 1);
  int& slot = slot_[static_cast<std::size_t>((index[2] * dims_[1] + index[1]) * dims_[0] + index[0])];
  if (slot < 0) {
    slot = static_cast<int>(cells_.size());
    cells_.push_back({{x, y, z}, {x, y, z}, h});
  } else {
    Cell& c = cells_[static_cast<std::size_t>(slot)];
    for (int a = 0; a < 3; ++a) {
      c.lo[a] = std::min(c.lo[a], q[a]);
      c.hi[a] = std::max(c.hi[a], q[a]);
    }
    c.h = std::max(c.h, h);
  }
  h_max_ = std::max(h_max_, h);
}

bool ReachMap::near_cell(int slot, const double* q, double h, double inflate) const {
  if (slot < 0) return false;
  const Cell& c = cells_[static_cast<std::size_t>(slot)];
  double gap2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double g = std::max(0.0, std::max(c.lo[a] - q[a], q[a] - c.hi[a]));
    gap2 += g * g;
  }
  const double reach = (h + c.h) * inflate;
  return gap2 < reach * reach;
}

bool ReachMap::reaches(double x, double y, double z, double h, double grow) const {
  if (cells_.empty()) return false;
  const double inflate = grow * (1.0 + 1e-9);
  const double widest = (h + h_max_) * inflate;
  const double q[3] = {x, y, z};
  // The query's own cell first: a bound particle next to active ones is
  // usually found there, without the scan.
  long home[3];
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    home[a] = index_of(q[a], a);
    inside = inside && home[a] >= 0 && home[a] < dims_[a];
  }
  if (inside && near_cell(slot_[static_cast<std::size_t>((home[2] * dims_[1] + home[1]) * dims_[0] + home[0])], q,
                          h, inflate))
    return true;
  long from[3], to[3];
  for (int a = 0; a < 3; ++a) {
    from[a] = std::max(0L, index_of(q[a] - widest, a));
    to[a] = std::min(dims_[a] - 1, index_of(q[a] + widest, a));
    if (from[a] > to[a]) return false;
  }
  for (long iz = from[2]; iz <= to[2]; ++iz)
    for (long iy = from[1]; iy <= to[1]; ++iy) {
      const std::size_t row = static_cast<std::size_t>((iz * dims_[1] + iy) * dims_[0]);
      for (long ix = from[0]; ix <= to[0]; ++ix)
        if (near_cell(slot_[row + static_cast<std::size_t>(ix)], q, h, inflate)) return true;
    }
  return false;
}

}  // namespace crater
