#include "test_meshes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "edgebench/core/clean.h"
#include "edgebench/core/quantize.h"

namespace edgebench::testing {

Mesh unit_cube() {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
  // The faces of meto's own test (test.py), which produced SPEC 3's reference vector. SPEC 3
  // lists another triangulation; see docs/SPEC-NOTES.md.
  m.faces = {0, 1, 2, 0, 2, 3, 0, 4, 5, 0, 5, 1, 1, 5, 6, 1, 6, 2, 2, 6, 7, 2, 7, 3, 3, 7, 4, 3, 4, 0, 4, 7, 6, 4, 6, 5};
  return m;
}

Mesh tetrahedron() {
  Mesh m;
  m.positions = {0.3f, 0.3f, 0.3f, 0.3f, -0.3f, -0.3f, -0.3f, 0.3f, -0.3f, -0.3f, -0.3f, 0.3f};
  m.faces = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
  return m;
}

QuantizedMesh cube_quantized() { return prepare_mesh(unit_cube()).quantized; }

QuantizedMesh grid(int n, int bins) { return grid(n, n, bins); }

QuantizedMesh grid(int nx, int ny, int bins) {
  QuantizedMesh m;
  m.bins = bins;
  const int step = std::max(1, (bins - 1) / std::max(1, std::max(nx, ny)));
  for (int y = 0; y <= ny; ++y)
    for (int x = 0; x <= nx; ++x) m.coords.insert(m.coords.end(), {uint16_t(x * step), uint16_t(y * step), 7});
  auto id = [&](int x, int y) { return uint32_t(y * (nx + 1) + x); };
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      m.faces.insert(m.faces.end(), {id(x, y), id(x + 1, y), id(x + 1, y + 1)});
      m.faces.insert(m.faces.end(), {id(x, y), id(x + 1, y + 1), id(x, y + 1)});
    }
  return m;
}

QuantizedMesh lattice_sphere(int rings, int segments) {
  QuantizedMesh m;
  auto add = [&](double x, double y, double z) {
    for (double c : {x, y, z}) m.coords.push_back(uint16_t(std::lround(255.5 + 250 * c)));
  };
  add(0, 0, 1);
  for (int r = 1; r < rings; ++r) {
    const double t = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double p = 2 * M_PI * s / segments;
      add(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
    }
  }
  add(0, 0, -1);
  const uint32_t south = uint32_t(m.vertex_count() - 1);
  auto ring = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) m.faces.insert(m.faces.end(), {0, ring(1, s), ring(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      m.faces.insert(m.faces.end(), {ring(r, s), ring(r + 1, s), ring(r + 1, s + 1)});
      m.faces.insert(m.faces.end(), {ring(r, s), ring(r + 1, s + 1), ring(r, s + 1)});
    }
  for (int s = 0; s < segments; ++s) m.faces.insert(m.faces.end(), {south, ring(rings - 1, s + 1), ring(rings - 1, s)});
  remove_bad_elements(m);
  return m;
}

QuantizedMesh single_triangle() {
  QuantizedMesh m;
  m.coords = {10, 20, 30, 400, 20, 30, 10, 300, 31};
  m.faces = {0, 1, 2};
  return m;
}

QuantizedMesh flat_pillow(int n, int step, int dx, int bins) {
  QuantizedMesh m;
  m.bins = bins;
  std::vector<uint32_t> top((n + 1) * (n + 1)), bottom((n + 1) * (n + 1));
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) {
      auto add = [&] {
        m.coords.insert(m.coords.end(), {uint16_t(x * step + dx), uint16_t(y * step), uint16_t(7)});
        return uint32_t(m.vertex_count() - 1);
      };
      const int i = y * (n + 1) + x;
      top[i] = add();
      bottom[i] = x == 0 || y == 0 || x == n || y == n ? top[i] : add();
    }
  auto t = [&](int x, int y) { return top[y * (n + 1) + x]; };
  auto b = [&](int x, int y) { return bottom[y * (n + 1) + x]; };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if ((x == n - 1 && y == 0) || (x == 0 && y == n - 1)) {
        m.faces.insert(m.faces.end(), {t(x, y), t(x + 1, y), t(x, y + 1), t(x + 1, y), t(x + 1, y + 1), t(x, y + 1)});
        m.faces.insert(m.faces.end(), {b(x, y), b(x, y + 1), b(x + 1, y), b(x + 1, y), b(x, y + 1), b(x + 1, y + 1)});
      } else {
        m.faces.insert(m.faces.end(), {t(x, y), t(x + 1, y), t(x + 1, y + 1), t(x, y), t(x + 1, y + 1), t(x, y + 1)});
        m.faces.insert(m.faces.end(), {b(x, y), b(x + 1, y + 1), b(x + 1, y), b(x, y), b(x, y + 1), b(x + 1, y + 1)});
      }
  return m;
}

void append(QuantizedMesh& a, const QuantizedMesh& b, int dz) {
  const uint32_t base = uint32_t(a.vertex_count());
  for (size_t i = 0; i < b.coords.size(); ++i)
    a.coords.push_back(uint16_t(std::min<int>(a.bins - 1, b.coords[i] + (i % 3 == 2 ? dz : 0))));
  for (uint32_t v : b.faces) a.faces.push_back(base + v);
}

QuantizedMesh random_mesh(std::mt19937& rng, int max_grid) {
  std::uniform_int_distribution<int> size(1, max_grid);
  QuantizedMesh m = grid(size(rng));
  std::bernoulli_distribution coin(0.5);
  if (coin(rng)) append(m, lattice_sphere(3 + size(rng) % 6, 3 + size(rng) % 9), 60);
  if (coin(rng)) append(m, grid(size(rng)), 120);
  std::uniform_real_distribution<double> u(0, 1);
  const double p_remove = u(rng) * 0.3, p_flip = coin(rng) ? u(rng) * 0.3 : 0.0;
  QuantizedMesh out;
  out.bins = m.bins;
  out.coords = m.coords;
  for (size_t f = 0; f < m.face_count(); ++f) {
    if (u(rng) < p_remove) continue;
    uint32_t a = m.faces[3 * f], b = m.faces[3 * f + 1], c = m.faces[3 * f + 2];
    if (u(rng) < p_flip) std::swap(b, c);
    out.faces.insert(out.faces.end(), {a, b, c});
  }
  // Non-manifold edges: a new apex vertex on an existing edge (a third face there).
  const int extra = coin(rng) ? int(size(rng) % 4) : 0;
  for (int k = 0; k < extra && out.face_count() > 0; ++k) {
    const size_t f = rng() % out.face_count();
    uint32_t a = out.faces[3 * f], b = out.faces[3 * f + 1];
    const uint32_t apex = uint32_t(out.vertex_count());
    out.coords.insert(out.coords.end(), {uint16_t(rng() % 512), uint16_t(rng() % 512), uint16_t(300 + k)});
    if (coin(rng)) std::swap(a, b);
    out.faces.insert(out.faces.end(), {a, b, apex});
  }
  // Non-manifold vertex: two triangles touching an existing vertex only.
  if (coin(rng) && out.vertex_count() > 0) {
    const uint32_t v = uint32_t(rng() % out.vertex_count());
    for (int k = 0; k < 2; ++k) {
      const uint32_t p = uint32_t(out.vertex_count());
      out.coords.insert(out.coords.end(), {uint16_t(500 - k), uint16_t(3 + 7 * k), uint16_t(480 + k)});
      out.coords.insert(out.coords.end(), {uint16_t(490 - k), uint16_t(40 + 9 * k), uint16_t(470 - k)});
      out.faces.insert(out.faces.end(), {v, p, p + 1});
    }
  }
  // Dedupe coordinates (random apexes may coincide) and drop what became bad.
  std::vector<uint32_t> remap(out.vertex_count());
  std::vector<uint16_t> coords;
  std::map<std::array<uint16_t, 3>, uint32_t> index;
  for (size_t i = 0; i < out.vertex_count(); ++i) {
    std::array<uint16_t, 3> c{out.coords[3 * i], out.coords[3 * i + 1], out.coords[3 * i + 2]};
    auto [it, inserted] = index.try_emplace(c, uint32_t(index.size()));
    if (inserted) coords.insert(coords.end(), c.begin(), c.end());
    remap[i] = it->second;
  }
  out.coords = coords;
  for (auto& v : out.faces) v = remap[v];
  remove_bad_elements(out);
  return out;
}

std::string to_string(const QuantizedMesh& m) {
  std::ostringstream s;
  s << m.vertex_count() << " vertices, " << m.face_count() << " faces:";
  for (size_t f = 0; f < m.face_count() && f < 64; ++f)
    s << " [" << m.faces[3 * f] << "," << m.faces[3 * f + 1] << "," << m.faces[3 * f + 2] << "]";
  return s.str();
}

Mesh uv_sphere(float r, int rings, int segments, bool normals) {
  const double pi = 3.14159265358979323846;
  Mesh m;
  for (int i = 0; i <= rings; ++i) {
    const double theta = pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * pi * j / segments;
      m.positions.insert(m.positions.end(), {float(r * std::sin(theta) * std::cos(phi)), float(-r * std::cos(theta)),
                                             float(r * std::sin(theta) * std::sin(phi))});
      const double n[3] = {std::sin(theta) * std::cos(phi), -std::cos(theta), std::sin(theta) * std::sin(phi)};
      if (normals)
        for (int k = 0; k < 3; ++k) m.normals.push_back(float(n[k]));
    }
  }
  auto id = [&](int i, int j) { return uint32_t(i * segments + (j % segments)); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.faces.insert(m.faces.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.insert(m.faces.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

}  // namespace edgebench::testing
