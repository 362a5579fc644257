#pragma once
// Which points could be a pair partner of a query point, cheaply and never
// wrongly: a coarse grid over a set of points, each occupied cell keeping
// the bounding box and the largest smoothing length of its points.
//
// reaches(q, h) is true when some cell's box is closer to q than
// grow·(h + h_cell): a superset of "some point p has |q − p| <
// grow·(h + h_p)", the neighbour search's own pair test. The box of the
// points, not of the cell, and the cell's own h make it tight where
// smoothing lengths differ several times across the model: in the 1400 m/s
// shot the active particles' largest h is 7 mm far out in the coarse mesh
// against 1 mm at the axis, and a test with that one largest h kept 50.8k
// mirror images that no list used, of 61.8k (tests/benchmark/sph_entries
// on the build before this map, 7d5dd80).
#include <cstddef>
#include <vector>

namespace crater {

class ReachMap {
 public:
  // An empty map over [lo, hi] with cells of `cell`; false (and the map
  // unusable: callers fall back to a plain box test) when it would have more
  // than max_cells cells.
  bool reset(const double* lo, const double* hi, double cell, double max_cells);
  // A point inside [lo, hi].
  void add(double x, double y, double z, double h);
  // Whether any added point p may have |q − p| < grow·(h + h_p). Inflated by
  // 1e-9, as the cell scan is, so that rounding never drops a pair.
  bool reaches(double x, double y, double z, double h, double grow) const;

 private:
  struct Cell {
    double lo[3], hi[3];
    double h;
  };
  long index_of(double q, int axis) const;
  // Whether the occupied cell at `slot` (none when negative) is within reach of q.
  bool near_cell(int slot, const double* q, double h, double inflate) const;
  double origin_[3] = {0.0, 0.0, 0.0};
  double inverse_cell_ = 0.0, h_max_ = 0.0;
  long dims_[3] = {0, 0, 0};
  std::vector<int> slot_;    // per grid cell: its index in cells_, or −1
  std::vector<Cell> cells_;  // the occupied ones
};

}  // namespace crater
