#include "sph/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>

#include "base/lanes.hpp"
#include "base/reductions.hpp"

namespace crater {

namespace {
constexpr double kMaxCellsPerAxis = 1073741824.0;  // 2^30
constexpr std::size_t kSearchBlock = 256;

// kLanes consecutive values from an unaligned address.
inline Lanes load_run(const double* values) {
  Lanes v;
  std::memcpy(&v, values, sizeof v);
  return v;
}
// Up to this many points a level is tested point by point (a scan of its
// cells visits about 25 rows, each with a square root and two floors).
constexpr std::size_t kFewPoints = 32;

// Level of a smoothing length: factors of two above the smallest.
int level_of(double h, double h_min) {
  int level = 0;
  double upper = 2.0 * h_min;
  while (level < NeighbourGrid::kMaxLevels - 1 && h >= upper) {
    upper *= 2.0;
    ++level;
  }
  return level;
}
}  // namespace

std::size_t NeighbourGrid::Level::bucket_of(long cx, long cy, long cz) const {
  if (!hashed) return static_cast<std::size_t>((cz * dims[1] + cy) * dims[0] + cx);
  const std::uint64_t hx = static_cast<std::uint64_t>(cx) * 73856093ULL;
  const std::uint64_t hy = static_cast<std::uint64_t>(cy) * 19349663ULL;
  const std::uint64_t hz = static_cast<std::uint64_t>(cz) * 83492791ULL;
  return static_cast<std::size_t>((hx ^ hy ^ hz) & hash_mask);
}

std::size_t NeighbourGrid::bucket_count() const {
  std::size_t sum = 0;
  for (const Level& level : levels_) sum += level.buckets;
  return sum;
}

bool NeighbourGrid::hashed() const {
  return std::any_of(levels_.begin(), levels_.end(), [](const Level& level) { return level.hashed; });
}

bool NeighbourGrid::size_level(Level& level, const double* lo, const double* hi, double radius_factor,
                               std::string& message) const {
  const double search_radius = 2.0 * level.h_max * radius_factor;
  const double cell_size = search_radius / static_cast<double>(kReachCells);
  if (!(cell_size > 0.0) || !std::isfinite(cell_size)) {
    std::ostringstream out;
    out << "SPH neighbour grid: search radius " << search_radius << " m is not a positive number";
    message = out.str();
    return false;
  }
  level.inverse_cell = 1.0 / cell_size;
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    level.origin[a] = lo[a];
    const double n = std::floor((hi[a] - lo[a]) * level.inverse_cell) + 1.0;
    if (n > kMaxCellsPerAxis) {
      std::ostringstream out;
      out << "SPH neighbour grid: particles spread over " << hi[a] - lo[a] << " m along axis " << a
          << ", more than 2^30 cells of " << cell_size << " m";
      message = out.str();
      return false;
    }
    level.dims[a] = static_cast<long>(n);
    cells *= n;
  }
  level.hashed = cells > 4.0 * static_cast<double>(level.count) + 4096.0;
  if (level.hashed) {
    std::size_t table = 1024;
    while (table < 2 * level.count) table *= 2;
    level.buckets = table;
    level.hash_mask = table - 1;
  } else {
    level.buckets = static_cast<std::size_t>(cells);
  }
  return true;
}

bool NeighbourGrid::build_levels(const double* x, const double* y, const double* z, const double* h,
                                 std::size_t count, double h_min, double radius_factor, std::size_t& keys,
                                 std::string& message) {
  // Each level's points, box and largest h; then the levels that hold
  // points, ascending in h (no allocation: at most kMaxLevels).
  Level raw[kMaxLevels];
  double box[kMaxLevels][6];
  for (std::size_t i = 0; i < count; ++i) {
    const int l = level_of(h[i], h_min);
    level_of_[i] = static_cast<std::uint8_t>(l);
    const double p[3] = {x[i], y[i], z[i]};
    if (raw[l].count++ == 0)
      for (int a = 0; a < 3; ++a) box[l][a] = box[l][3 + a] = p[a];
    raw[l].h_max = std::max(raw[l].h_max, h[i]);
    for (int a = 0; a < 3; ++a) {
      box[l][a] = std::min(box[l][a], p[a]);
      box[l][3 + a] = std::max(box[l][3 + a], p[a]);
    }
  }
  std::uint8_t rank[kMaxLevels] = {};
  std::size_t first = 0;
  keys = 0;
  for (int l = 0; l < kMaxLevels; ++l) {
    if (raw[l].count == 0) continue;
    Level level = raw[l];
    if (!size_level(level, box[l], box[l] + 3, radius_factor, message)) return false;
    level.key_base = keys;
    level.first = first;
    keys += 2 * level.buckets;
    first += level.count;
    rank[l] = static_cast<std::uint8_t>(levels_.size());
    levels_.push_back(level);
  }
  for (std::size_t i = 0; i < count; ++i) level_of_[i] = rank[level_of_[i]];
  return true;
}

bool NeighbourGrid::sort(const double* x, const double* y, const double* z, const double* h,
                         const std::uint8_t* kind, std::size_t count, double radius_factor,
                         std::vector<int>& order, std::string& message) {
  order.resize(count);
  for (auto& c : cell_) c.resize(count);
  for (auto& c : unsorted_cell_) c.resize(count);
  keys_.resize(count);
  level_of_.resize(count);
  levels_.clear();
  levels_.reserve(kMaxLevels);
  if (count == 0) return true;
  double h_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(x[i] + y[i] + z[i])) {
      std::ostringstream out;
      out << "SPH neighbour grid: point " << i << " has a non-finite position";
      message = out.str();
      return false;
    }
    if (!(h[i] > 0.0) || !std::isfinite(h[i])) {
      std::ostringstream out;
      out << "SPH neighbour grid: point " << i << " has smoothing length " << h[i]
          << " m, not a positive number";
      message = out.str();
      return false;
    }
    h_min = std::min(h_min, h[i]);
  }

  std::size_t keys = 0;
  if (!build_levels(x, y, z, h, count, h_min, radius_factor, keys, message)) return false;

  // Counting sort on (level, bucket, kind): kind-0 points first in each bucket.
  bucket_offsets_.assign(keys + 1, 0);
  for (std::size_t i = 0; i < count; ++i) {
    const Level& level = levels_[level_of_[i]];
    const double p[3] = {x[i], y[i], z[i]};
    long c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = std::min(static_cast<long>((p[a] - level.origin[a]) * level.inverse_cell), level.dims[a] - 1);
      unsorted_cell_[a][i] = static_cast<int>(c[a]);
    }
    keys_[i] = level.key_base + 2 * level.bucket_of(c[0], c[1], c[2]) + (kind[i] ? 1 : 0);
    ++bucket_offsets_[keys_[i] + 1];
  }
  for (std::size_t b = 0; b < keys; ++b) bucket_offsets_[b + 1] += bucket_offsets_[b];
  cursor_.assign(bucket_offsets_.begin(), bucket_offsets_.end() - 1);
  for (std::size_t i = 0; i < count; ++i) {
    const int slot = cursor_[keys_[i]]++;
    order[slot] = static_cast<int>(i);
    for (int a = 0; a < 3; ++a) cell_[a][slot] = unsorted_cell_[a][i];
  }
  return true;
}

void NeighbourGrid::scan_level(const Level& level, const int* own_cell, std::size_t i, int span,
                               const double* x, const double* y, const double* z, const double* h,
                               const std::uint8_t* kind, double radius_factor, Found& out) const {
  const double xi = x[i], yi = y[i], zi = z[i], hi = h[i];
  const double factor2 = radius_factor * radius_factor;
  auto test = [&](int j) {
    if (static_cast<std::size_t>(j) == i) return;
    const double ddx = xi - x[j], ddy = yi - y[j], ddz = zi - z[j];
    const double reach = hi + h[j];
    if (ddx * ddx + ddy * ddy + ddz * ddz < factor2 * reach * reach) out.room(1)[out.used++] = j;
  };
  // test() over the points first … stop − 1, kLanes at a time from
  // contiguous loads (the same comparisons, pushed in the same order).
  // Every candidate is written, and the count advanced only for the near
  // ones: the outcome is close to a coin toss, so a branch on it would
  // mispredict about every other time.
  auto test_run = [&](int first, int stop) {
    if (stop <= first) return;
    int* slots = out.room(static_cast<std::size_t>(stop - first));
    std::size_t used = out.used;
    int j = first;
    for (; j + kLanes <= stop; j += kLanes) {
      const Lanes ddx = xi - load_run(x + j), ddy = yi - load_run(y + j), ddz = zi - load_run(z + j);
      const Lanes reach = hi + load_run(h + j);
      const auto near = ddx * ddx + ddy * ddy + ddz * ddz < factor2 * reach * reach;
      for (int l = 0; l < kLanes; ++l) {
        slots[used] = j + l;
        used += static_cast<std::size_t>((near[l] != 0) & (static_cast<std::size_t>(j + l) != i));
      }
    }
    out.used = used;
    for (; j < stop; ++j) test(j);
  };
  // Only the cells that meet the sphere of the largest radius this
  // searcher can have in this level, row by row (in cell units, inflated
  // by 1e-9 so rounding never drops a candidate; the distance test decides).
  const double rel[3] = {(xi - level.origin[0]) * level.inverse_cell, (yi - level.origin[1]) * level.inverse_cell,
                         (zi - level.origin[2]) * level.inverse_cell};
  const double radius = radius_factor * (hi + level.h_max) * level.inverse_cell * (1.0 + 1e-9);
  const double radius2 = radius * radius;
  // A level out of reach costs a box test: its points fill [0, dims) cells.
  double box_gap2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double g = std::max(0.0, std::max(-rel[a], rel[a] - static_cast<double>(level.dims[a])));
    box_gap2 += g * g;
  }
  if (box_gap2 >= radius2) return;
  // A level of a few points is cheaper tested whole than scanned by rows
  // (ascending, the order a dense grid's scan gives).
  if (level.count <= kFewPoints) {
    for (std::size_t j = level.first; j < level.first + level.count; ++j)
      if (span == 2 || kind[j] == 0) test(static_cast<int>(j));
    return;
  }
  long ci[3];
  long R = kReachCells;  // enough for a searcher of the level: its reach is at most 2 cells
  for (int a = 0; a < 3; ++a) ci[a] = own_cell ? own_cell[a] : static_cast<long>(std::floor(rel[a]));
  if (!own_cell) R = std::max(R, static_cast<long>(std::ceil(radius)));
  auto gap = [](long c, double r) {  // distance from r to cell c along one axis
    return std::max(0.0, std::max(static_cast<double>(c) - r, r - static_cast<double>(c + 1)));
  };
  long z_lo = std::max(ci[2] - R, static_cast<long>(std::floor(rel[2] - radius)));
  long z_hi = std::min(ci[2] + R, static_cast<long>(std::floor(rel[2] + radius)));
  long y_lo = std::max(ci[1] - R, static_cast<long>(std::floor(rel[1] - radius)));
  long y_hi = std::min(ci[1] + R, static_cast<long>(std::floor(rel[1] + radius)));
  if (!level.hashed) {
    z_lo = std::max(z_lo, 0L);
    z_hi = std::min(z_hi, level.dims[2] - 1);
    y_lo = std::max(y_lo, 0L);
    y_hi = std::min(y_hi, level.dims[1] - 1);
  }
  const int* offsets = bucket_offsets_.data() + level.key_base;
  for (long cz = z_lo; cz <= z_hi; ++cz) {
    const double gz = gap(cz, rel[2]);
    for (long cy = y_lo; cy <= y_hi; ++cy) {
      const double gy = gap(cy, rel[1]);
      const double rest = radius2 - gz * gz - gy * gy;
      if (rest <= 0.0) continue;
      const double half_width = std::sqrt(rest);
      long lo = std::max(ci[0] - R, static_cast<long>(std::floor(rel[0] - half_width)));
      long hi_x = std::min(ci[0] + R, static_cast<long>(std::floor(rel[0] + half_width)));
      if (!level.hashed) {
        lo = std::max(lo, 0L);
        hi_x = std::min(hi_x, level.dims[0] - 1);
        if (lo > hi_x) continue;
      }
      if (!level.hashed && span == 2) {
        // Dense grid, kind-0 searcher: the cells of a row are
        // consecutive buckets, one contiguous run of sorted points.
        test_run(offsets[2 * level.bucket_of(lo, cy, cz)], offsets[2 * level.bucket_of(hi_x, cy, cz) + 2]);
        continue;
      }
      for (long cx = lo; cx <= hi_x; ++cx) {
        const std::size_t key = 2 * level.bucket_of(cx, cy, cz);
        const int stop = offsets[key + static_cast<std::size_t>(span)];
        for (int j = offsets[key]; j < stop; ++j) {
          if (level.hashed && (cell_[0][j] != cx || cell_[1][j] != cy || cell_[2][j] != cz)) continue;
          test(j);
        }
      }
    }
  }
}

void NeighbourGrid::find_neighbours(const double* x, const double* y, const double* z,
                                    const double* h, const std::uint8_t* kind,
                                    const std::uint8_t* searches, std::size_t count,
                                    double radius_factor, NeighbourLists& lists) {
  lists.offsets.assign(count + 1, 0);
  const std::size_t blocks = (count + kSearchBlock - 1) / kSearchBlock;
  if (block_lists_.size() < blocks) block_lists_.resize(blocks);
  const long block_count = static_cast<long>(blocks);

#pragma omp parallel for schedule(dynamic, 4) if (static_cast<long>(count) > kParallelThreshold)
  for (long b = 0; b < block_count; ++b) {
    Found& out = block_lists_[b];
    out.used = 0;
    const std::size_t first = static_cast<std::size_t>(b) * kSearchBlock;
    const std::size_t last = std::min(count, first + kSearchBlock);
    std::size_t own = 0;  // the level of sorted point i (levels are contiguous ranges)
    for (std::size_t i = first; i < last; ++i) {
      const std::size_t before = out.used;
      while (i >= levels_[own].first + levels_[own].count) ++own;
      if (searches[i]) {
        // Kind-1 searchers see only the kind-0 head of each bucket.
        const int span = kind[i] ? 1 : 2;
        const int cell[3] = {cell_[0][i], cell_[1][i], cell_[2][i]};
        for (std::size_t l = 0; l < levels_.size(); ++l)
          scan_level(levels_[l], l == own ? cell : nullptr, i, span, x, y, z, h, kind, radius_factor, out);
      }
      lists.offsets[i + 1] = static_cast<int>(out.used - before);
    }
  }
  for (std::size_t i = 0; i < count; ++i) lists.offsets[i + 1] += lists.offsets[i];
  lists.neighbours.resize(static_cast<std::size_t>(lists.offsets[count]));
#pragma omp parallel for schedule(static) if (static_cast<long>(count) > kParallelThreshold * 16)
  for (long b = 0; b < block_count; ++b) {
    const Found& in = block_lists_[b];
    const int start = lists.offsets[static_cast<std::size_t>(b) * kSearchBlock];
    std::copy(in.slots.begin(), in.slots.begin() + static_cast<long>(in.used), lists.neighbours.begin() + start);
  }
}

}  // namespace crater
