// Nearest neighbours among surface samples on a uniform grid: the cloud sorted by cell (one
// counting sort), queries answered in cell order from rings of cells around them. Surface
// samples fill a thin shell of cells evenly, so a query looks at a few dozen points; the rare
// query far from every sample (a prediction off by a large offset) goes to a SurfaceTree instead.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace edgebench::detail {

class PointGrid {
 public:
  // `cloud`: n x 6 floats (xyz, normal), n > 0, finite; only xyz are indexed. Cost: O(n + cells)
  // time, 16 bytes per point plus 4 per cell (about n / 8 occupied, at most 2^24 in all).
  explicit PointGrid(const std::vector<float>& cloud);

  // For each query point (n x 6), the index of the nearest cloud point and the squared distance,
  // both computed in double from the floats (so the same neighbour a brute-force search in
  // double finds, up to exact ties). Parallel (TBB) over queries in cell order.
  void nearest(const std::vector<float>& queries, std::vector<size_t>& index, std::vector<double>& dist2) const;

 private:
  struct Cell {
    int x, y, z;
  };
  // The cell holding p, or the nearest one for a point outside the grid.
  Cell cell_of(const float* p) const {
    int c[3];
    for (int k = 0; k < 3; ++k) {
      const double t = (double(p[k]) - origin_[k]) * inv_cell_;  // truncation is floor for t >= 0
      c[k] = t <= 0 ? 0 : t >= double(dims_[k] - 1) ? dims_[k] - 1 : int(t);
    }
    return {c[0], c[1], c[2]};
  }
  // Searches rings 0..kMaxRing (3) around q's cell; false when the nearest point may lie beyond them.
  bool search(const float* q, size_t& best, double& best_d2) const;

  struct Point {
    float x, y, z;
    uint32_t index;  // in the cloud
  };
  size_t cell_index(const Cell& c) const { return (size_t(c.z) * size_t(dims_[1]) + size_t(c.y)) * size_t(dims_[0]) + size_t(c.x); }
  void choose_cells(size_t n, const double lo[3], const double hi[3]);
  void scan_cell(size_t cell, const double q[3], size_t& best, double& best_d2) const;

  const std::vector<float>& cloud_;
  double origin_[3] = {0, 0, 0}, cell_size_ = 1, inv_cell_ = 1;
  int dims_[3] = {1, 1, 1};
  std::vector<uint32_t> cell_start_;  // dims x*y*z + 1 offsets into points_
  std::vector<Point> points_;         // the cloud in cell order
};

}  // namespace edgebench::detail
