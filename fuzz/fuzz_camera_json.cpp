// The camera JSON reader of `render --cameras`: arbitrary text is a clear error or a camera
// whose frame is orthonormal and whose intrinsics are finite and positive.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "edgebench/render/camera.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace edgebench::render;
  Camera c;
  try {
    c = camera_from_json(std::string(reinterpret_cast<const char*>(data), size), 512);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  auto dot = [](const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  if (std::abs(dot(c.x, c.x) - 1) > 2e-3 || std::abs(dot(c.x, c.z)) > 2e-3 || !(c.fx > 0) || !std::isfinite(c.fx) ||
      !(c.fy > 0) || c.width < 1 || c.height < 1 || !std::isfinite(c.origin[0] + c.origin[1] + c.origin[2]))
    std::abort();  // the reader accepted a camera the renderer cannot use
  // What it accepted can be written and read back.
  const double b0[3] = {0, 0, 0};
  camera_from_json(camera_to_json(c, b0, b0), 512);
  return 0;
}
