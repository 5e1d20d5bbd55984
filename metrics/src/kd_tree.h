// nanoflann's KD-tree over an n x 6 float cloud (xyz indexed): the metrics' radius searches
// (NDC's edge points).
#pragma once
#include <nanoflann.hpp>
#include <vector>

namespace edgebench::detail {

struct CloudAdaptor {
  const std::vector<float>& p;
  size_t kdtree_get_point_count() const { return p.size() / 6; }
  double kdtree_get_pt(size_t i, size_t d) const { return p[6 * i + d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor, double>,
                                                   CloudAdaptor, 3, size_t>;

}  // namespace edgebench::detail
