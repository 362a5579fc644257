#pragma once
// Cell grids for the SPH neighbour search (DESIGN §3.6), rebuilt every
// cycle.
//
// Levels. Smoothing lengths differ by several times within one search: h
// follows the element size of a graded mesh (h0) and then the density
// (up to 2 h0), and spalled particles far out in the coarse mesh carry the
// largest. One grid sized by the largest h made a fine particle test about
// 45 candidates for every neighbour in the paper's shot. So the points are
// split by smoothing length into levels of a factor of two each (level L
// holds h ∈ [2^L, 2^{L+1}) · h_min; the last level takes the rest), and
// each level has its own grid, sized by its own largest h. A searcher scans
// every level with the radius it can reach there, so the candidates it tests
// are about the points within its own reach, whatever the spread of h.
//
// Points are sorted into (level, cell) order by a counting sort (stable,
// so the order is a pure function of the input order: independent of the
// thread count). Each point has a kind: kind 0 (active particles and their
// mirror images) is found by every searcher; kind 1 (bound particles and
// their images) is found only by kind-0 searchers, so bound–bound pairs
// never appear. Within a cell the kind-0 points come first, so a kind-1
// searcher scans only the head of each cell.
//
// Memory stays bounded by the point count whatever the spread: a level's
// grid is dense over its points' bounding box when that box holds at most
// 4·count + 4096 cells, and otherwise a hash of the cell coordinates into
// a table of about 2·count buckets (each point keeps its cell coordinates,
// so a hash collision costs a rejected candidate, never a wrong or
// duplicated neighbour). A spread beyond 2^30 cells along an axis (about
// 1300 km at a 1.26 mm cell) is refused.
//
// A level's cells are half its largest search radius, radius_factor·2·h_max,
// so a searcher of that level scans the 5×5×5 cells around its own (in a
// dense grid one contiguous run of sorted points per row): 42% fewer
// candidates than 3×3×3 cells of the full radius. A searcher with a larger
// h scans as many cells of a finer level as its reach covers.
//
// Lists are CSR over the sorted points, both directions stored: i's list
// holds every j with |x_i − x_j| < radius_factor · (h_i + h_j), in a fixed
// order (levels ascending, then the cells in z, y, x order, then sorted
// order within a cell). With a single level this is the order of the one
// grid it replaces.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace crater {

struct NeighbourLists {
  std::vector<int> offsets;     // size count + 1
  std::vector<int> neighbours;  // sorted-point indices
  int begin(std::size_t i) const { return offsets[i]; }
  int end(std::size_t i) const { return offsets[i + 1]; }
};

class NeighbourGrid {
 public:
  // Cells span a level's search radius / kReachCells.
  static constexpr long kReachCells = 2;
  // Levels of a factor of two in h; the last one holds every larger h.
  static constexpr int kMaxLevels = 8;

  // Sorts the points into (level, cell) order: order[k] is the input index
  // of the k-th sorted point. find_neighbours must be called with the same
  // radius_factor. Returns false (with a message) when the spread is
  // refused or a position or smoothing length is not a finite positive
  // number.
  bool sort(const double* x, const double* y, const double* z, const double* h,
            const std::uint8_t* kind, std::size_t count, double radius_factor,
            std::vector<int>& order, std::string& message);

  // Lists for the points with searches[i] != 0, over the points as sorted
  // by the last sort (all arrays indexed in sorted order). Points that do
  // not search get empty lists.
  void find_neighbours(const double* x, const double* y, const double* z, const double* h,
                       const std::uint8_t* kind, const std::uint8_t* searches, std::size_t count,
                       double radius_factor, NeighbourLists& lists);

  // Buckets over all levels.
  std::size_t bucket_count() const;
  // Whether any level is hashed.
  bool hashed() const;
  // Levels that hold points in the last sort.
  int level_count() const { return static_cast<int>(levels_.size()); }

 private:
  struct Level {
    double origin[3] = {0.0, 0.0, 0.0};
    double inverse_cell = 0.0;
    double h_max = 0.0;
    long dims[3] = {0, 0, 0};
    bool hashed = false;
    std::size_t buckets = 0, hash_mask = 0;
    std::size_t key_base = 0;  // its first key in bucket_offsets_
    std::size_t first = 0, count = 0;  // its range of sorted points
    std::size_t bucket_of(long cx, long cy, long cz) const;
  };
  bool size_level(Level& level, const double* lo, const double* hi, double radius_factor,
                  std::string& message) const;
  // levels_ and level_of_ (each point's index in levels_) for the points
  // of a sort; keys: the buckets' key count, 2 per bucket over all levels.
  bool build_levels(const double* x, const double* y, const double* z, const double* h, std::size_t count,
                    double h_min, double radius_factor, std::size_t& keys, std::string& message);
  // The neighbours found by one block of searchers. The slots beyond
  // `used` are room already allocated, so a run of candidates can be
  // written whole and only the near ones counted (no branch per outcome).
  struct Found {
    std::vector<int> slots;
    std::size_t used = 0;
    int* room(std::size_t n) {
      if (used + n > slots.size()) slots.resize(2 * (used + n));
      return slots.data();
    }
  };
  // Appends to out the neighbours of searcher i among the points of one
  // level. own_cell: i's cell when the level is its own, else null.
  void scan_level(const Level& level, const int* own_cell, std::size_t i, int span, const double* x,
                  const double* y, const double* z, const double* h, const std::uint8_t* kind,
                  double radius_factor, Found& out) const;

  std::vector<Level> levels_;
  std::vector<int> cell_[3];              // per sorted point, in its level's grid
  std::vector<int> bucket_offsets_;       // Σ 2·buckets + 1: [kind 0 | kind 1] per bucket, level-major
  std::vector<std::size_t> keys_;         // scratch, per input point
  std::vector<std::uint8_t> level_of_;    // scratch, per input point
  std::vector<int> unsorted_cell_[3];     // scratch
  std::vector<int> cursor_;               // scratch, per key
  std::vector<Found> block_lists_;        // per block of searchers, reused
};

}  // namespace crater
