// Nearest neighbours for queries far from a surface sample: a binary tree whose every node
// carries two boxes, one axis-aligned and one in the frame of its points' principal axes.
//
// Why not axis-aligned boxes alone (a KD-tree): a query at distance d from a flat patch of
// samples finds its nearest sample near the foot of its perpendicular, but an axis-aligned box
// of side R around a tilted patch comes within about d - R of the query, so the tree opens every
// leaf within sqrt(2 d R) of the foot: thousands of points per query when the two clouds of a
// Chamfer lie a unit apart (nanoflann's tree: 23 s for two 400k-point tetrahedra facing each
// other, against 0.38 s overlapping; docs/BENCHMARKS.md). The box in a flat patch's own frame
// is as thin as the patch, so its distance to the query grows with the in-plane offset and only
// leaves near the foot open; in the plane a second rectangle, turned 45 degrees, cuts the
// corners the first overhangs beyond a triangle's edge. A node that straddles a crease (a sharp
// edge: not flat, normals in two groups) is split between the two sides first, so that its
// children are flat again.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace edgebench::detail {

using DoublePair = double __attribute__((vector_size(16)));  // two siblings' values, one per lane

class SurfaceTree {
 public:
  // `cloud`: n x 6 floats (xyz, normal), n > 0, finite. The frames come from the points; the
  // normals only tell the two sides of a crease apart (a cloud without them gets the same
  // answers, slower where sharp edges face the queries: 1.5x for two tetrahedra facing each
  // other). Cost: O(n log n) time (per node a median split and two passes over its points, a
  // depth of O(log n)); about 60 bytes per point, 90 while building.
  explicit SurfaceTree(const std::vector<float>& cloud);

  // The nearest cloud point to q: the least squared distance (in double from the floats), ties
  // to the lower index, whatever the tree's shape. `best`/`best_d2` may come in holding a cloud
  // point and its distance (a neighbouring query's answer): the search then starts from that
  // point's leaf, which only makes it shorter. Cost: O(log n) bound tests per query when the
  // surface near the answer is flat at the scale of a leaf, more along a crease.
  void nearest(const double q[3], size_t& best, double& best_d2) const;

 private:
  using Pair = DoublePair;
  template <class Lane>
  struct Bounds {
    Lane lo[3], hi[3];              // axis-aligned box of the node's points
    Lane centre[3];                 // the box in the node's frame: the points' mean,
    Lane axis[3][3];                //   their principal axes (axis[0] the least spread),
    Lane extent_lo[5], extent_hi[5];  //   their range along each, and of t1 + t2 and t1 - t2
                                      //   (t the coordinates: a square turned 45 degrees, scaled
                                      //   by sqrt 2), all rounded outwards
  };
  struct Link {
    uint32_t begin, end;  // the node's points in xs_, ys_, zs_, indices_
    uint32_t left;        // children left, left + 1 (always odd); 0 for a leaf
  };
  struct Sample {  // while building: a point and its normal
    float x, y, z;
    uint32_t index;
    float nx, ny, nz;
  };
  void build(uint32_t self);
  uint32_t split_at_crease(uint32_t begin, uint32_t end, const Bounds<double>& bounds);
  Bounds<double> fit_bounds(uint32_t begin, uint32_t end) const;
  void visit(uint32_t node, const double q[3], double slack, size_t& best, double& best_d2) const;
  template <class Lane>
  static Lane lower_bound_d2(const Bounds<Lane>& bounds, const double q[3], double slack);

  std::vector<Sample> samples_;         // while building
  Bounds<double> root_;                 // node 0
  std::vector<Bounds<Pair>> siblings_;  // nodes 2k + 1 and 2k + 2 in siblings_[k]
  double span_ = 0;                     // the root box's width + depth + height
  std::vector<Link> links_;             // by node
  std::vector<uint32_t> parent_;        // by node (the root's is 0)
  std::vector<float> xs_, ys_, zs_;     // the points, leaf after leaf
  std::vector<uint32_t> indices_;       // and their indices in the cloud
  std::vector<uint32_t> leaf_of_;       // by cloud index
};

}  // namespace edgebench::detail
