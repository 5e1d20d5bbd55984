#include "point_grid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "surface_tree.h"
#include "z_order.h"

namespace edgebench::detail {
namespace {

constexpr double kPointsPerCell = 8;         // measured: 6 to 16 within noise, 2 and 3 slower (docs/BENCHMARKS.md)
constexpr double kMaxCells = double(1 << 24);
constexpr int kMaxRing = 3;                  // beyond: the SurfaceTree (a query far from every sample)

}  // namespace

// Cells sized for a surface: a first guess from the box's surface area, then one correction from
// how full the occupied cells are (points per occupied cell grow with the cell's area).
void PointGrid::choose_cells(size_t n, const double lo[3], const double hi[3]) {
  double ext[3];
  for (int k = 0; k < 3; ++k) ext[k] = hi[k] - lo[k], origin_[k] = lo[k];
  const double area = 2 * (ext[0] * ext[1] + ext[1] * ext[2] + ext[2] * ext[0]);
  const double longest = std::max({ext[0], ext[1], ext[2]});
  double h = area > 0 ? std::sqrt(area * kPointsPerCell / double(n)) : longest > 0 ? longest * kPointsPerCell / double(n) : 1;
  auto set = [&](double size) {
    for (;;) {
      double cells = 1;
      for (int k = 0; k < 3; ++k) cells *= std::max(1.0, std::ceil(ext[k] / size));
      if (cells <= kMaxCells) break;
      size *= 1.26;  // cube root of 2: half the cells
    }
    cell_size_ = size, inv_cell_ = 1 / size;
    for (int k = 0; k < 3; ++k) dims_[k] = int(std::max(1.0, std::ceil(ext[k] / size)));
  };
  set(h);
  std::vector<uint8_t> occupied(size_t(dims_[0]) * size_t(dims_[1]) * size_t(dims_[2]), 0);
  for (size_t i = 0; i < n; ++i) occupied[cell_index(cell_of(&cloud_[6 * i]))] = 1;
  const double used = double(std::count(occupied.begin(), occupied.end(), uint8_t(1)));
  set(h * std::clamp(std::sqrt(kPointsPerCell * used / double(n)), 0.25, 4.0));
}

PointGrid::PointGrid(const std::vector<float>& cloud) : cloud_(cloud) {
  const size_t n = cloud.size() / 6;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = cloud[k];
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], double(cloud[6 * i + k])), hi[k] = std::max(hi[k], double(cloud[6 * i + k]));
  choose_cells(n, lo, hi);
  // Counting sort by cell.
  std::vector<uint32_t> key(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 8192), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) key[i] = uint32_t(cell_index(cell_of(&cloud[6 * i])));
  });
  cell_start_.assign(size_t(dims_[0]) * size_t(dims_[1]) * size_t(dims_[2]) + 1, 0);
  for (uint32_t k : key) ++cell_start_[k + 1];
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  std::vector<uint32_t> next(cell_start_.begin(), cell_start_.end() - 1);
  points_.resize(n);
  for (size_t i = 0; i < n; ++i) points_[next[key[i]]++] = {cloud[6 * i], cloud[6 * i + 1], cloud[6 * i + 2], uint32_t(i)};
}

inline void PointGrid::scan_cell(size_t cell, const double q[3], size_t& best, double& best_d2) const {
  for (uint32_t i = cell_start_[cell]; i < cell_start_[cell + 1]; ++i) {
    const Point& p = points_[i];
    const double dx = double(p.x) - q[0], dy = double(p.y) - q[1], dz = double(p.z) - q[2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    if (d2 < best_d2 || (d2 == best_d2 && p.index < best)) best_d2 = d2, best = p.index;  // ties: the lower index, in any visit order
  }
}

// Ring r is the shell of cells at Chebyshev distance r from q's cell; a cell is read only when
// its box is nearer than the best point so far (squared box distance = the sum of the three
// per-axis slab distances, computed once per query). After ring r, every unvisited point lies
// outside the (2r + 1)^3 block, so at least the distance from q to the block's nearest inner
// face away (faces on the grid's border have nothing beyond them): then the search stops.
bool PointGrid::search(const float* qf, size_t& best, double& best_d2) const {
  const Cell c = cell_of(qf);
  const double q[3] = {qf[0], qf[1], qf[2]};
  for (int k = 0; k < 3; ++k) {  // a query that far outside the grid is the tree's
    const double outside = std::max(origin_[k] - q[k], q[k] - (origin_[k] + dims_[k] * cell_size_));
    if (outside > kMaxRing * cell_size_) return false;
  }
  const int cc[3] = {c.x, c.y, c.z};
  double slab[3][2 * kMaxRing + 1];  // squared distance from q to the slab of cell cc + o, o = -kMaxRing..kMaxRing
  for (int k = 0; k < 3; ++k)
    for (int o = -kMaxRing; o <= kMaxRing; ++o) {
      const double lo = origin_[k] + (cc[k] + o) * cell_size_, hi = lo + cell_size_;
      const double d = q[k] < lo ? lo - q[k] : q[k] > hi ? q[k] - hi : 0;
      slab[k][o + kMaxRing] = d * d;
    }
  best_d2 = std::numeric_limits<double>::infinity();
  scan_cell(cell_index(c), q, best, best_d2);
  for (int r = 0; r <= kMaxRing; ++r) {
    for (int z = std::max(c.z - r, 0); r > 0 && z <= std::min(c.z + r, dims_[2] - 1); ++z) {
      const double dz = slab[2][z - c.z + kMaxRing];
      if (dz >= best_d2) continue;
      for (int y = std::max(c.y - r, 0); y <= std::min(c.y + r, dims_[1] - 1); ++y) {
        const double dzy = dz + slab[1][y - c.y + kMaxRing];
        if (dzy >= best_d2) continue;
        const size_t row = (size_t(z) * size_t(dims_[1]) + size_t(y)) * size_t(dims_[0]);
        const bool whole_row = std::abs(z - c.z) == r || std::abs(y - c.y) == r;
        const int step = whole_row ? 1 : 2 * r;  // inside the shell's rows only the two ends
        for (int x = whole_row ? std::max(c.x - r, 0) : c.x - r; x <= std::min(c.x + r, dims_[0] - 1); x += step)
          if (x >= 0 && dzy + slab[0][x - c.x + kMaxRing] < best_d2) scan_cell(row + size_t(x), q, best, best_d2);
      }
    }
    double bound = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      if (cc[k] - r > 0) bound = std::min(bound, q[k] - (origin_[k] + (cc[k] - r) * cell_size_));
      if (cc[k] + r < dims_[k] - 1) bound = std::min(bound, origin_[k] + (cc[k] + r + 1) * cell_size_ - q[k]);
    }
    if (std::isinf(bound) || best_d2 <= bound * bound) return best_d2 < std::numeric_limits<double>::infinity();
  }
  return false;
}

void PointGrid::nearest(const std::vector<float>& queries, std::vector<size_t>& index, std::vector<double>& dist2) const {
  const size_t n = queries.size() / 6;
  index.assign(n, 0);
  dist2.assign(n, std::numeric_limits<double>::infinity());
  // Queries in order of 4 x 4 x 4 blocks of cells, so neighbouring queries read the same cells.
  const int bd[3] = {(dims_[0] + 3) / 4, (dims_[1] + 3) / 4, (dims_[2] + 3) / 4};
  std::vector<uint32_t> block(n), start(size_t(bd[0]) * size_t(bd[1]) * size_t(bd[2]) + 1, 0), order(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 8192), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const Cell c = cell_of(&queries[6 * i]);
      block[i] = uint32_t((size_t(c.z / 4) * size_t(bd[1]) + size_t(c.y / 4)) * size_t(bd[0]) + size_t(c.x / 4));
    }
  });
  for (uint32_t b : block) ++start[b + 1];
  for (size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  for (size_t i = 0; i < n; ++i) order[start[block[i]]++] = uint32_t(i);

  std::vector<uint8_t> far(n, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) {
      const uint32_t i = order[k];
      far[i] = !search(&queries[6 * i], index[i], dist2[i]);
    }
  });
  std::vector<uint32_t> rest;  // in memory order, which the Z-order sort reads fastest
  for (size_t i = 0; i < n; ++i)
    if (far[i]) rest.push_back(uint32_t(i));
  if (rest.empty()) return;
  sort_in_z_order(queries, rest);  // cell order does not serve queries outside the grid: they all fall in its border cells
  // Gathered in that order first: independent loads the processor overlaps, where inside the
  // search each would stall it.
  const size_t m = rest.size();
  std::vector<float> far_xyz(3 * m);
  std::vector<double> far_d2(m);
  std::vector<size_t> far_index(m);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, m, 8192), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) {
      const size_t i = rest[k];
      for (int c = 0; c < 3; ++c) far_xyz[3 * k + size_t(c)] = queries[6 * i + size_t(c)];
      far_index[k] = index[i], far_d2[k] = dist2[i];
    }
  });
  const SurfaceTree tree(cloud_);
  // Each far query starts from its predecessor's answer, a point near its own nearest, so the
  // tree search is short (the answer is the same without it).
  tbb::parallel_for(tbb::blocked_range<size_t>(0, m, 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) {
      const double q[3] = {far_xyz[3 * k], far_xyz[3 * k + 1], far_xyz[3 * k + 2]};
      if (k > r.begin()) {
        const size_t guess = far_index[k - 1];
        const float* p = &cloud_[6 * guess];
        const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2], d2 = dx * dx + dy * dy + dz * dz;
        if (d2 < far_d2[k] || (d2 == far_d2[k] && guess < far_index[k])) far_index[k] = guess, far_d2[k] = d2;
      }
      tree.nearest(q, far_index[k], far_d2[k]);
    }
  });
  for (size_t k = 0; k < m; ++k) index[rest[k]] = far_index[k], dist2[rest[k]] = far_d2[k];
}

}  // namespace edgebench::detail
