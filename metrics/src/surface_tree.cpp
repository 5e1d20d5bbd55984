#include "surface_tree.h"

#include <Eigen/Eigenvalues>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>

namespace edgebench::detail {
namespace {

constexpr uint32_t kLeafPoints = 16;  // measured: 12 and 24 2-5% slower, 8 and 32 about 10%
constexpr uint32_t kCreaseLeafPoints = 2;
constexpr double kCreaseThickness = 0.05;     // thickness / width above which a node is bent (not flat)
constexpr double kCreaseNormalSpread = 0.01;  // variance of the normals (about 6 degrees) above which they disagree
constexpr double kCreaseTightness = 0.2;      // the two sides' spread / the whole's, below which they are two groups
                                              // (an even spread split in half: 0.25)
// Bounds are computed in double; these margins keep them at or below the true distance despite
// rounding (a few ulps of the coordinates' size), so pruning never drops a nearer point or a
// tie: extents widened by kRoundUp, distances lowered as nearest() derives.
constexpr double kRoundUp = 1 + 1e-12;
constexpr double kRelativeSlack = 1e-12;

}  // namespace

SurfaceTree::SurfaceTree(const std::vector<float>& cloud) {
  const size_t n = cloud.size() / 6;
  samples_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const float* c = &cloud[6 * i];
    samples_[i] = {c[0], c[1], c[2], uint32_t(i), c[3], c[4], c[5]};
  }
  links_.reserve(2 * (n / (kLeafPoints / 2) + 1));
  siblings_.reserve(links_.capacity() / 2);
  parent_.reserve(links_.capacity());
  links_.push_back({0, uint32_t(n), 0});
  parent_.push_back(0);
  build(0);
  xs_.resize(n), ys_.resize(n), zs_.resize(n), indices_.resize(n);
  for (size_t i = 0; i < n; ++i) xs_[i] = samples_[i].x, ys_[i] = samples_[i].y, zs_[i] = samples_[i].z, indices_[i] = samples_[i].index;
  std::vector<Sample>().swap(samples_);
  leaf_of_.resize(n);
  for (uint32_t node = 0; node < links_.size(); ++node)
    if (links_[node].left == 0)
      for (uint32_t i = links_[node].begin; i < links_[node].end; ++i) leaf_of_[indices_[i]] = node;
}

// A node is split across a crease when it has one (its points are not flat and their normals
// disagree): the two sides become flat children. Otherwise, or when that split would peel off
// fewer than 1/16 of the points (which keeps the depth logarithmic), at the median along its
// box's longest side. Leaves hold at most kLeafPoints points, fewer where bent. A node's
// children sit side by side (left, left + 1) and are appended before either subtree, so a
// node's index depends only on the cloud.
void SurfaceTree::build(uint32_t self) {
  const uint32_t begin = links_[self].begin, end = links_[self].end, count = end - begin;
  const Bounds<double> bounds = fit_bounds(begin, end);
  if (self == 0) {
    root_ = bounds;
    span_ = (bounds.hi[0] - bounds.lo[0]) + (bounds.hi[1] - bounds.lo[1]) + (bounds.hi[2] - bounds.lo[2]);
  } else {  // node 2k + 1 is lane 0 of siblings_[k], node 2k + 2 lane 1
    Bounds<Pair>& pair = siblings_[(self - 1) / 2];
    const int lane = (self & 1) ? 0 : 1;
    for (int k = 0; k < 3; ++k) {
      pair.lo[k][lane] = bounds.lo[k], pair.hi[k][lane] = bounds.hi[k], pair.centre[k][lane] = bounds.centre[k];
      for (int j = 0; j < 3; ++j) pair.axis[k][j][lane] = bounds.axis[k][j];
    }
    for (int a = 0; a < 5; ++a) pair.extent_lo[a][lane] = bounds.extent_lo[a], pair.extent_hi[a][lane] = bounds.extent_hi[a];
  }
  const double thickness = bounds.extent_hi[0] - bounds.extent_lo[0];
  const double width = std::max(bounds.extent_hi[2] - bounds.extent_lo[2], bounds.extent_hi[1] - bounds.extent_lo[1]);
  const bool bent = thickness > kCreaseThickness * width;
  if (count <= (bent ? kCreaseLeafPoints : kLeafPoints)) return;
  uint32_t mid = bent ? split_at_crease(begin, end, bounds) : begin;
  if (mid == begin) {  // the median along the box's longest side
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (bounds.hi[k] - bounds.lo[k] > bounds.hi[axis] - bounds.lo[axis]) axis = k;
    mid = begin + count / 2;
    std::nth_element(samples_.begin() + begin, samples_.begin() + mid, samples_.begin() + end, [axis](const Sample& a, const Sample& b) {
      const float pa = (&a.x)[axis], pb = (&b.x)[axis];
      return pa < pb || (pa == pb && a.index < b.index);
    });
  }
  const uint32_t left = uint32_t(links_.size());
  links_[self].left = left;
  links_.push_back({begin, mid, 0});
  links_.push_back({mid, end, 0});
  siblings_.emplace_back();
  parent_.push_back(self);
  parent_.push_back(self);
  build(left);
  build(left + 1);
}

// Partitions the node's points by their normals along the normals' widest spread, at the mean
// (which lies between the two sides of a crease), each normal first turned to the side of the
// node's least-spread axis (a normal and its opposite describe the same plane). Returns the
// first point of the second side, or `begin` (the points untouched) when the normals hardly
// differ (or the cloud has none), spread evenly rather than in two groups, or when a side
// would hold fewer than 1/16 of the points (which keeps the depth logarithmic).
uint32_t SurfaceTree::split_at_crease(uint32_t begin, uint32_t end, const Bounds<double>& bounds) {
  const uint32_t count = end - begin;
  const Eigen::Vector3d axis(bounds.axis[0][0], bounds.axis[0][1], bounds.axis[0][2]);
  auto turned = [&](const Sample& p) {
    const Eigen::Vector3d v(p.nx, p.ny, p.nz);
    return v.dot(axis) < 0 ? Eigen::Vector3d(-v) : v;
  };
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum2 = Eigen::Matrix3d::Zero();
  for (uint32_t i = begin; i < end; ++i) {
    const Eigen::Vector3d v = turned(samples_[i]);
    mean += v, sum2 += v * v.transpose();
  }
  mean /= double(count);
  const Eigen::Matrix3d cov = sum2 / double(count) - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  if (!(eig.eigenvalues()[2] > kCreaseNormalSpread)) return begin;
  const Eigen::Vector3d spread = eig.eigenvectors().col(2);
  const double threshold = mean.dot(spread);
  auto first_side = [&](const Sample& p) { return turned(p).dot(spread) < threshold; };
  // Two groups of normals, each tight (a crease), or a smooth spread (a curved surface, where a
  // split by the normals would cut rings out of a sphere, whose boxes hold its inside)?
  uint32_t first = 0;
  double side_sum[2] = {0, 0}, side_sum2[2] = {0, 0};
  for (uint32_t i = begin; i < end; ++i) {
    const double key = turned(samples_[i]).dot(spread) - threshold;
    const int side = key < 0 ? 0 : 1;
    first += 1 - side, side_sum[side] += key, side_sum2[side] += key * key;
  }
  if (std::min(first, count - first) < std::max(count / 16, 1u)) return begin;
  const double within = side_sum2[0] - side_sum[0] * side_sum[0] / first + side_sum2[1] - side_sum[1] * side_sum[1] / (count - first);
  if (!(within < kCreaseTightness * eig.eigenvalues()[2] * count)) return begin;
  return uint32_t(std::partition(samples_.begin() + begin, samples_.begin() + end, first_side) - samples_.begin());
}

// The node's two boxes. The frame: the principal axes of its points (the least-spread one
// first: a flat patch's normal), from one pass of sums about the first point (the box in the
// same pass), then the points' range along each axis, rounded outwards. Any orthonormal frame
// gives a valid bound; this one makes a flat patch's box as thin as the patch.
SurfaceTree::Bounds<double> SurfaceTree::fit_bounds(uint32_t begin, uint32_t end) const {
  Bounds<double> b;
  const float* origin = &samples_[begin].x;
  double sum[3] = {0, 0, 0}, sum2[6] = {0, 0, 0, 0, 0, 0};  // xx yy zz xy xz yz
  for (int k = 0; k < 3; ++k) b.lo[k] = b.hi[k] = origin[k];
  for (uint32_t i = begin; i < end; ++i) {
    const float* p = &samples_[i].x;
    for (int k = 0; k < 3; ++k) b.lo[k] = std::min(b.lo[k], double(p[k])), b.hi[k] = std::max(b.hi[k], double(p[k]));
    const double x = double(p[0]) - origin[0], y = double(p[1]) - origin[1], z = double(p[2]) - origin[2];
    sum[0] += x, sum[1] += y, sum[2] += z;
    sum2[0] += x * x, sum2[1] += y * y, sum2[2] += z * z, sum2[3] += x * y, sum2[4] += x * z, sum2[5] += y * z;
  }
  const double count = double(end - begin);
  const double m[3] = {sum[0] / count, sum[1] / count, sum[2] / count};
  Eigen::Matrix3d cov;
  cov(0, 0) = sum2[0] - m[0] * sum[0], cov(1, 1) = sum2[1] - m[1] * sum[1], cov(2, 2) = sum2[2] - m[2] * sum[2];
  cov(0, 1) = cov(1, 0) = sum2[3] - m[0] * sum[1];
  cov(0, 2) = cov(2, 0) = sum2[4] - m[0] * sum[2];
  cov(1, 2) = cov(2, 1) = sum2[5] - m[1] * sum[2];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  Eigen::Matrix3d frame = eig.eigenvectors();
  if (!frame.allFinite() || !(std::abs(frame.determinant()) > 0.999)) frame = Eigen::Matrix3d::Identity();
  for (int a = 0; a < 3; ++a) {
    b.centre[a] = origin[a] + m[a];
    for (int k = 0; k < 3; ++k) b.axis[a][k] = frame(k, a);
  }
  for (int a = 0; a < 5; ++a) b.extent_lo[a] = b.extent_hi[a] = 0;
  for (uint32_t i = begin; i < end; ++i) {
    const float* p = &samples_[i].x;
    const double v[3] = {p[0] - b.centre[0], p[1] - b.centre[1], p[2] - b.centre[2]};
    double t[5];
    for (int a = 0; a < 3; ++a) t[a] = v[0] * b.axis[a][0] + v[1] * b.axis[a][1] + v[2] * b.axis[a][2];
    t[3] = t[1] + t[2], t[4] = t[1] - t[2];  // as lower_bound_d2 computes them
    for (int a = 0; a < 5; ++a) b.extent_lo[a] = std::min(b.extent_lo[a], t[a]), b.extent_hi[a] = std::max(b.extent_hi[a], t[a]);
  }
  for (int a = 0; a < 5; ++a) b.extent_lo[a] *= kRoundUp, b.extent_hi[a] *= kRoundUp;
  return b;
}

namespace {

// The larger value in each lane: one instruction on SSE2 (a vector `a > b ? a : b` compiles
// to four).
double lane_max(double a, double b) { return a > b ? a : b; }
DoublePair lane_max(DoublePair a, DoublePair b) {
#if defined(__SSE2__)
  return _mm_max_pd(a, b);
#else
  return a > b ? a : b;
#endif
}

}  // namespace

// A lower bound on the squared distance from q to a node's points, in each lane: the larger of
// the distances to the axis-aligned box and to the box in the node's frame (their intersection
// holds the points), lowered by the rounding margin (nearest() says why it suffices). `Lane`
// is double for one node or a pair of doubles for two siblings.
template <class Lane>
Lane SurfaceTree::lower_bound_d2(const Bounds<Lane>& b, const double q[3], double slack) {
  const Lane zero = Lane{} * 0;
  Lane box = zero;
  Lane v[3];
  for (int k = 0; k < 3; ++k) {
    const Lane d = lane_max(lane_max(b.lo[k] - q[k], q[k] - b.hi[k]), zero);
    box += d * d;
    v[k] = q[k] - b.centre[k];
  }
  Lane t[5], d2[5];
  for (int a = 0; a < 3; ++a) t[a] = v[0] * b.axis[a][0] + v[1] * b.axis[a][1] + v[2] * b.axis[a][2];
  t[3] = t[1] + t[2], t[4] = t[1] - t[2];
  for (int a = 0; a < 5; ++a) {
    const Lane d = lane_max(lane_max(b.extent_lo[a] - t[a], t[a] - b.extent_hi[a]), zero);
    d2[a] = d * d;
  }
  // In the plane, the points lie in two rectangles (the axes', and the one turned by 45
  // degrees, which cuts the first's corners; its coordinates are sqrt 2 times the distances,
  // hence the half): the distance to both is at least the larger.
  const Lane framed = d2[0] + lane_max(d2[1] + d2[2], (d2[3] + d2[4]) * 0.5);
  return lane_max(box, framed) * (1 - kRelativeSlack) - slack;
}

void SurfaceTree::visit(uint32_t index, const double q[3], double slack, size_t& best, double& best_d2) const {
  const Link& node = links_[index];
  if (node.left == 0) {
    // The distances first (a loop the compiler vectorizes), then the least, ties to the lower index.
    double d2[kLeafPoints];
    const uint32_t count = node.end - node.begin;
    const float *x = &xs_[node.begin], *y = &ys_[node.begin], *z = &zs_[node.begin];
    for (uint32_t i = 0; i < count; ++i) {
      const double dx = double(x[i]) - q[0], dy = double(y[i]) - q[1], dz = double(z[i]) - q[2];
      d2[i] = dx * dx + dy * dy + dz * dz;
    }
    for (uint32_t i = 0; i < count; ++i)
      if (d2[i] <= best_d2) {
        const uint32_t at = indices_[node.begin + i];
        if (d2[i] < best_d2 || at < best) best_d2 = d2[i], best = at;
      }
    return;
  }
  const Pair bound = lower_bound_d2(siblings_[(node.left - 1) / 2], q, slack);
  const double bl = bound[0], br = bound[1];
  const uint32_t near = bl <= br ? node.left : node.left + 1;
  const double far_bound = bl <= br ? br : bl;
  if (std::min(bl, br) <= best_d2) visit(near, q, slack, best, best_d2);
  if (far_bound <= best_d2) visit(near == node.left ? node.left + 1 : node.left, q, slack, best, best_d2);
}

// With a known point, from its leaf up: every other point lies in a sibling of the leaf or of
// one of its ancestors, each searched unless its bound rules it out. A known point is usually
// near the answer, so this skips most of the descent from the root.
void SurfaceTree::nearest(const double q[3], size_t& best, double& best_d2) const {
  // The bounds' rounding margin: a distance of e = kRelativeSlack * size, size that of the
  // numbers involved (q's offset from the cloud plus the cloud's extent, which bounds every
  // node's centre and extents), far above the few ulps double arithmetic loses. The true
  // distance is at least sqrt(framed) - e; squared, at least (1 - d) framed - e^2 / d for any
  // d > 0 (as 2 e x <= d x^2 + e^2 / d), which needs no square root: d = kRelativeSlack.
  double size = 3 * span_;
  for (int k = 0; k < 3; ++k) size += std::abs(q[k] - root_.centre[k]);
  const double slack = kRelativeSlack * size * size;
  if (!(best_d2 < std::numeric_limits<double>::infinity()) || best >= leaf_of_.size()) {
    if (lower_bound_d2(root_, q, slack) <= best_d2) visit(0, q, slack, best, best_d2);
    return;
  }
  uint32_t node = leaf_of_[best];
  visit(node, q, slack, best, best_d2);
  while (node != 0) {
    const bool is_left = node & 1;  // children: 2k + 1 (left), 2k + 2
    const uint32_t sibling = is_left ? node + 1 : node - 1;
    if (lower_bound_d2(siblings_[(node - 1) / 2], q, slack)[is_left ? 1 : 0] <= best_d2) visit(sibling, q, slack, best, best_d2);
    node = parent_[node];
  }
}

}  // namespace edgebench::detail
