// Cameras of G-Objaverse-style conditioning views (SPEC 6): the 40-index layout, pinhole
// intrinsics, and the per-view camera JSON.
//
// Frames. The render frame is Blender's: Z up, the object's front facing -Y (the loader's
// glTF frame maps as (x, y, z) -> (x, -z, y)). A camera's axes are OpenCV's: x right, y down,
// z forward, written in the render frame. Pixel (i, j) covers [i, i+1) x [j, j+1); a point
// with camera coordinates (X, Y, Z) projects to u = fx X / Z + cx, v = fy Y / Z + cy.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace edgebench::render {

struct Camera {
  double origin[3] = {0, 0, 0};
  double x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};  // right, down, forward (unit)
  double fx = 0, fy = 0, cx = 0, cy = 0;                           // pixels
  int width = 0, height = 0;
  // How the pose was made, recorded in the JSON; view -1 for a camera read from a file.
  int view = -1;
  double azimuth_deg = 0, elevation_deg = 0, distance = 0;
};

constexpr int kViewCount = 40;

// Blender's 50 mm lens on a 36 mm sensor: fx = fy = 711.111 px at 512 (FOV 39.598 degrees).
inline double focal_pixels(int resolution) { return resolution * 50.0 / 36.0; }

// SPEC 6 ranges: ring A (views 0-23) elevation 5..30 degrees, ring B (27-38) -5..5.
// The default camera distance: the normalized object (longest side 1, centred) lies inside
// the sphere of radius sqrt(3)/2 about the origin, whose silhouette fits the 39.6-degree
// field of view from r / sin(FOV / 2) = 2.557 on. 2.6 leaves a margin of ~4 px at 512, so
// no view of any normalized object is cropped (2.0 cropped 15% of the corpus's views).
constexpr double kDefaultDistance = 2.6;

// The distance from which a sphere of `radius` about the point the cameras look at spans
// `fill` (0..1] of the frame's width: its silhouette's radius r / sqrt(d^2 - r^2) equals
// fill x tan(FOV / 2), so d = r sqrt(1 + 1 / (fill tan(FOV / 2))^2). Anything inside the
// sphere stays in the frame.
double distance_to_fill(double radius, double fill, int resolution);

struct ViewLayoutOptions {
  int resolution = 512;
  double distance_min = kDefaultDistance, distance_max = kDefaultDistance;  // equal: a fixed distance
  bool random_elevation = false;  // false: ring A at 20 degrees, ring B at 0
  bool elevation_per_object = false;  // with random_elevation: one draw per object and ring (G-Objaverse's), not per view
  uint64_t seed = 0;
};

// Absolute azimuth of view `index` in degrees, counter-clockwise from +X seen from above:
// 15 k on ring A, 30 (k - 27) on ring B, 0 for top and bottom. EdgeRunner's azimuth relative
// to the front is (this + 90) % 360.
double view_azimuth(int index);

// Cameras for `views` of object `uid`. The distance (one per object) and, with
// random_elevation, each ring view's elevation are drawn from (seed, uid, view), or with
// elevation_per_object one per ring from (seed, uid, ring); view 24 repeats view 0 and 39
// repeats 27 exactly. Throws std::invalid_argument for an index
// outside 0..39 or a bad option.
std::vector<Camera> make_view_cameras(const std::vector<int>& views, const std::string& uid,
                                      const ViewLayoutOptions& options);

// A camera at `origin` looking at `target`; `up` picks the image's up direction (it must not
// be parallel to the view direction).
Camera look_at(const double origin[3], const double target[3], const double up[3], int resolution);

// "all" (0..39), "front" (EdgeRunner's front-facing 12-23 and 33-39), or a list such as
// "0,5,12-23". Throws std::invalid_argument naming the bad part.
std::vector<int> parse_views(const std::string& spec);

// SPEC 6 JSON: origin, x, y, z, x_fov, y_fov, bbox; plus what makes it reproducible (view,
// azimuth, elevation, distance, fx, fy, cx, cy, width, height).
std::string camera_to_json(const Camera& camera, const double bbox_min[3], const double bbox_max[3]);

// Reads a camera JSON written by camera_to_json or by G-Objaverse (origin, x, y, z, x_fov,
// y_fov). `resolution` applies when the file has no width/height. Throws
// std::invalid_argument for malformed input: missing or non-finite fields, axes that are not
// an orthonormal right-handed frame (1e-3), a field of view outside (0, 180) degrees.
Camera camera_from_json(const std::string& text, int resolution);

}  // namespace edgebench::render
