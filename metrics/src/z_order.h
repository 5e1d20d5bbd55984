// Z order (Morton order): the order PointGrid answers its far queries in, each starting from
// its predecessor's answer.
#pragma once
#include <cstdint>
#include <vector>

namespace edgebench::detail {

// `which` (indices of points in an n x 6 float cloud, xyz first) reordered along the Z curve
// over the box of those points, 2^21 steps a side; points in one step keep their order in
// `which`. Non-finite coordinates sort as the box's low corner. Cost: O(m) for m = which.size()
// (a radix sort of 63-bit codes: six passes of 11 bits; std::sort below 2048 points),
// 24 bytes of scratch per point.
void sort_in_z_order(const std::vector<float>& cloud, std::vector<uint32_t>& which);

}  // namespace edgebench::detail
