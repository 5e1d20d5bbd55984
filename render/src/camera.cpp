#include "edgebench/render/camera.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "edgebench/core/face_normals.h"
#include "edgebench/core/random.h"

namespace edgebench::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFixedElevationA = 20.0, kFixedElevationB = 0.0;

double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
bool normalize(double v[3]) {
  const double n = std::sqrt(dot(v, v));
  if (!(n > 1e-12)) return false;
  for (int i = 0; i < 3; ++i) v[i] /= n;
  return true;
}

// The view whose pose `index` repeats (24 -> 0, 39 -> 27): duplicates share every draw.
int pose_of(int index) { return index == 24 ? 0 : index == 39 ? 27 : index; }

double view_elevation(int index, const std::string& uid, const ViewLayoutOptions& o) {
  const int pose = pose_of(index);
  if (pose == 25) return 90.0;
  if (pose == 26) return -90.0;
  const bool ring_a = pose < 24;
  if (!o.random_elevation) return ring_a ? kFixedElevationA : kFixedElevationB;
  if (o.elevation_per_object) {  // one ring elevation for the object: every view of a ring alike
    Random r(derive_seed(o.seed, uid, ring_a ? 0 : 1, "render-object-elevation"));
    return ring_a ? r.uniform(5.0, 30.0) : r.uniform(-5.0, 5.0);
  }
  Random r(derive_seed(o.seed, uid, uint64_t(pose), "render-elevation"));
  return ring_a ? r.uniform(5.0, 30.0) : r.uniform(-5.0, 5.0);
}

}  // namespace

double distance_to_fill(double radius, double fill, int resolution) {
  if (!(fill > 0 && fill <= 1)) throw std::invalid_argument("--fill must lie in (0, 1]");
  const double t = fill * (resolution / 2.0) / focal_pixels(resolution);  // fill x tan(FOV / 2)
  return radius * std::sqrt(1 + 1 / (t * t));
}

double view_azimuth(int index) {
  const int pose = pose_of(index);
  if (pose < 24) return 15.0 * pose;
  if (pose >= 27) return 30.0 * (pose - 27);
  return 0.0;
}

Camera look_at(const double origin[3], const double target[3], const double up[3], int resolution) {
  Camera c;
  for (int i = 0; i < 3; ++i) c.origin[i] = origin[i], c.z[i] = target[i] - origin[i];
  if (!normalize(c.z)) throw std::invalid_argument("camera origin equals its target");
  cross(c.z, up, c.x);  // right = forward x up
  if (!normalize(c.x)) throw std::invalid_argument("camera up direction is parallel to the view direction");
  cross(c.z, c.x, c.y);  // down = forward x right
  c.width = c.height = resolution;
  c.fx = c.fy = focal_pixels(resolution);
  c.cx = c.cy = resolution / 2.0;
  return c;
}

std::vector<Camera> make_view_cameras(const std::vector<int>& views, const std::string& uid,
                                      const ViewLayoutOptions& o) {
  if (o.resolution < 1 || o.resolution > 16384) throw std::invalid_argument("resolution must be 1..16384");
  if (!(o.distance_min > 0) || !(o.distance_max >= o.distance_min) || !std::isfinite(o.distance_max))
    throw std::invalid_argument("camera distance must be positive and the range A,B must have A <= B");
  const double distance = o.distance_min == o.distance_max
                              ? o.distance_min
                              : Random(derive_seed(o.seed, uid, 0, "render-distance")).uniform(o.distance_min, o.distance_max);
  std::vector<Camera> cameras;
  for (int view : views) {
    if (view < 0 || view >= kViewCount) throw std::invalid_argument("view index " + std::to_string(view) + " is outside 0..39");
    const double az = view_azimuth(view) * kPi / 180, el = view_elevation(view, uid, o);
    const double e = el * kPi / 180;
    const double target[3] = {0, 0, 0}, up_z[3] = {0, 0, 1}, up_y[3] = {0, 1, 0};
    // Top and bottom views look along Z (exactly: cos(90 degrees) is not 0 in floating point);
    // their image up is +Y, the object's back.
    const bool vertical = std::abs(el) == 90.0;
    const double origin[3] = {vertical ? 0 : distance * std::cos(e) * std::cos(az), vertical ? 0 : distance * std::cos(e) * std::sin(az),
                              vertical ? std::copysign(distance, el) : distance * std::sin(e)};
    cameras.push_back(look_at(origin, target, vertical ? up_y : up_z, o.resolution));
    Camera& c = cameras.back();
    c.view = view, c.azimuth_deg = view_azimuth(view), c.elevation_deg = el, c.distance = distance;
  }
  return cameras;
}

std::vector<int> parse_views(const std::string& spec) {
  std::vector<int> views;
  if (spec == "all") {
    for (int i = 0; i < kViewCount; ++i) views.push_back(i);
    return views;
  }
  if (spec == "front") {
    for (int i = 12; i <= 23; ++i) views.push_back(i);
    for (int i = 33; i <= 39; ++i) views.push_back(i);
    return views;
  }
  size_t start = 0;
  while (start <= spec.size()) {
    size_t end = spec.find(',', start);
    if (end == std::string::npos) end = spec.size();
    const std::string part = spec.substr(start, end - start);
    int a = -1, b = -1;
    char dash = 0, extra = 0;
    const int n = std::sscanf(part.c_str(), "%d%c%d%c", &a, &dash, &b, &extra);
    if (n == 1) b = a;
    const bool ok = (n == 1 || (n == 3 && dash == '-')) && a >= 0 && b >= a && b < kViewCount;
    if (!ok) throw std::invalid_argument("views: '" + part + "' is not a view index or range within 0..39 (or use all, front)");
    for (int v = a; v <= b; ++v) views.push_back(v);
    start = end + 1;
  }
  return views;
}

std::string camera_to_json(const Camera& c, const double bmin[3], const double bmax[3]) {
  using nlohmann::json;
  auto vec = [](const double v[3]) { return json::array({v[0], v[1], v[2]}); };
  json j;
  j["origin"] = vec(c.origin), j["x"] = vec(c.x), j["y"] = vec(c.y), j["z"] = vec(c.z);
  j["x_fov"] = 2 * std::atan(c.width / (2 * c.fx));
  j["y_fov"] = 2 * std::atan(c.height / (2 * c.fy));
  j["bbox"] = json::array({vec(bmin), vec(bmax)});
  j["fx"] = c.fx, j["fy"] = c.fy, j["cx"] = c.cx, j["cy"] = c.cy, j["width"] = c.width, j["height"] = c.height;
  if (c.view >= 0) j["view"] = c.view;
  j["azimuth"] = c.azimuth_deg, j["elevation"] = c.elevation_deg, j["distance"] = c.distance;
  return j.dump(2) + "\n";
}

Camera camera_from_json(const std::string& text, int resolution) {
  using nlohmann::json;
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object()) throw std::invalid_argument("camera JSON is not a JSON object");
  auto number = [&](const json& v, const std::string& what) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) throw std::invalid_argument("camera JSON: " + what + " is not a finite number");
    return v.get<double>();
  };
  auto field = [&](const char* name) -> const json& {
    if (!j.contains(name)) throw std::invalid_argument(std::string("camera JSON: missing \"") + name + "\"");
    return j[name];
  };
  auto vec = [&](const char* name, double out[3]) {
    const json& v = field(name);
    if (!v.is_array() || v.size() != 3) throw std::invalid_argument(std::string("camera JSON: \"") + name + "\" is not 3 numbers");
    for (int i = 0; i < 3; ++i) out[i] = number(v[i], name);
  };
  Camera c;
  vec("origin", c.origin), vec("x", c.x), vec("y", c.y), vec("z", c.z);
  for (const double* a : {c.x, c.y, c.z})
    if (std::abs(dot(a, a) - 1) > 1e-3) throw std::invalid_argument("camera JSON: an axis is not a unit vector");
  double zx[3];
  cross(c.z, c.x, zx);
  if (std::abs(dot(c.x, c.y)) > 1e-3 || std::abs(dot(c.x, c.z)) > 1e-3 || std::abs(dot(c.y, c.z)) > 1e-3 || dot(zx, c.y) < 0.999)
    throw std::invalid_argument("camera JSON: x, y, z are not a right-handed orthonormal frame (right, down, forward)");
  auto size = [&](const char* name) {
    if (!j.contains(name)) return resolution;
    const double v = number(j[name], name);
    if (!(v >= 1 && v <= 16384) || v != std::floor(v)) throw std::invalid_argument(std::string("camera JSON: ") + name + " must be an integer 1..16384");
    return int(v);
  };
  c.width = size("width"), c.height = size("height");
  const double x_fov = number(field("x_fov"), "x_fov"), y_fov = number(field("y_fov"), "y_fov");
  for (double f : {x_fov, y_fov})
    if (!(f > 1e-6 && f < kPi - 1e-6)) throw std::invalid_argument("camera JSON: field of view outside (0, 180) degrees");
  c.fx = c.width / (2 * std::tan(x_fov / 2));
  c.fy = c.height / (2 * std::tan(y_fov / 2));
  c.cx = c.width / 2.0, c.cy = c.height / 2.0;
  // Our own files carry the intrinsics exactly (a re-render then matches bit for bit).
  for (auto [name, value] : {std::pair{"fx", &c.fx}, std::pair{"fy", &c.fy}, std::pair{"cx", &c.cx}, std::pair{"cy", &c.cy}}) {
    if (!j.contains(name)) continue;
    *value = number(j[name], name);
    if (!(*value > 0 && *value < 1e6)) throw std::invalid_argument(std::string("camera JSON: ") + name + " must be positive");
  }
  // The pose as the file gives it, else as its origin says (a G-Objaverse file has no pose
  // fields): a re-render keeps every field it was given.
  const double d = std::sqrt(dot(c.origin, c.origin));
  c.distance = j.contains("distance") ? number(j["distance"], "distance") : d;
  c.elevation_deg = j.contains("elevation") ? number(j["elevation"], "elevation") : (d > 0 ? std::asin(c.origin[2] / d) * 180 / kPi : 0);
  c.azimuth_deg = j.contains("azimuth") ? number(j["azimuth"], "azimuth")
                                        : std::fmod(std::atan2(c.origin[1], c.origin[0]) * 180 / kPi + 360, 360);
  if (j.contains("view")) {
    const double v = number(j["view"], "view");
    if (!(v >= 0 && v < 1e6) || v != std::floor(v)) throw std::invalid_argument("camera JSON: view must be a whole number >= 0");
    c.view = int(v);
  }
  return c;
}

}  // namespace edgebench::render
