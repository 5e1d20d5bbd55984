// Near-duplicate dedupe (issue 34): the surface distance it drops by, the geometry it keeps
// between runs, and what prep drops on generated variants and on the corpora. Distances are
// checked against a brute-force re-computation written here, independently of
// surface_hausdorff (another point-triangle distance, no Embree, a plain grid).
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "cli_runner.h"
#include "edgebench/load/base64.h"
#include "edgebench/load/load.h"
#include "edgebench/load/load_isolated.h"
#include "edgebench/core/quantize.h"
#include "edgebench/load/quantized_mesh_codec.h"
#include "edgebench/core/surface_hausdorff.h"
#include "edgebench/load/write.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "test_meshes.h"

namespace edgebench {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// --- the independent re-computation ----------------------------------------------------------

struct V3 {
  double x, y, z;
};
V3 sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

double segment_distance(V3 p, V3 a, V3 b) {
  const V3 d = sub(b, a);
  const double l = dot(d, d), t = l > 0 ? std::clamp(dot(sub(p, a), d) / l, 0.0, 1.0) : 0.0;
  const V3 q{a.x + t * d.x, a.y + t * d.y, a.z + t * d.z};
  return std::sqrt(dot(sub(p, q), sub(p, q)));
}

// The foot of the perpendicular when it falls inside the triangle (same-side tests), else the
// nearest of the three edges.
double triangle_distance(V3 p, V3 a, V3 b, V3 c) {
  const V3 n = cross(sub(b, a), sub(c, a));
  const double nn = dot(n, n);
  if (nn > 0) {
    const double h = dot(sub(p, a), n) / nn;
    const V3 f{p.x - h * n.x, p.y - h * n.y, p.z - h * n.z};
    if (dot(cross(sub(b, a), sub(f, a)), n) >= 0 && dot(cross(sub(c, b), sub(f, b)), n) >= 0 &&
        dot(cross(sub(a, c), sub(f, c)), n) >= 0)
      return std::fabs(h) * std::sqrt(nn);
  }
  return std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
}

V3 vertex(const Mesh& m, uint32_t v) { return {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]}; }

// Points on every face: a barycentric lattice fine enough that every point of the face lies
// within `step` of one (spacing <= step * sqrt(3) / ... : edges of the sub-triangles <= step,
// covering radius <= step / sqrt(3) < step).
std::vector<V3> surface_points(const Mesh& m, double step) {
  std::vector<V3> out;
  for (size_t f = 0; f < m.face_count(); ++f) {
    const V3 a = vertex(m, m.faces[3 * f]), b = vertex(m, m.faces[3 * f + 1]), c = vertex(m, m.faces[3 * f + 2]);
    const double longest = std::max({std::sqrt(dot(sub(b, a), sub(b, a))), std::sqrt(dot(sub(c, b), sub(c, b))),
                                     std::sqrt(dot(sub(a, c), sub(a, c)))});
    const int n = std::max(1, int(std::ceil(longest / step)));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double u = double(i) / n, v = double(j) / n, w = 1 - u - v;
        out.push_back({w * a.x + u * b.x + v * c.x, w * a.y + u * b.y + v * c.y, w * a.z + u * b.z + v * c.z});
      }
  }
  return out;
}

// max over the points of their distance to `to`: the faces whose boxes reach a point's cell or
// its 26 neighbours when one of them lies within a cell width (no farther face can be nearer),
// else every face. The cells cover the box of `to`, one cell beyond it.
double farthest_point_distance(const std::vector<V3>& points, const Mesh& to, double cell) {
  auto distance = [&](const V3& p, uint32_t f) {
    return triangle_distance(p, vertex(to, to.faces[3 * f]), vertex(to, to.faces[3 * f + 1]), vertex(to, to.faces[3 * f + 2]));
  };
  V3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (uint32_t v = 0; v < to.vertex_count(); ++v) {
    const V3 p = vertex(to, v);
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const V3 origin{lo.x - cell, lo.y - cell, lo.z - cell};
  const long n[3] = {long((hi.x - origin.x) / cell) + 2, long((hi.y - origin.y) / cell) + 2, long((hi.z - origin.z) / cell) + 2};
  auto index = [&](long x, long y, long z) { return size_t((z * n[1] + y) * n[0] + x); };
  auto cell_of = [&](const V3& p, long c[3]) {
    c[0] = long(std::floor((p.x - origin.x) / cell)), c[1] = long(std::floor((p.y - origin.y) / cell)), c[2] = long(std::floor((p.z - origin.z) / cell));
  };
  std::vector<std::vector<uint32_t>> grid(size_t(n[0] * n[1] * n[2]));
  for (uint32_t f = 0; f < to.face_count(); ++f) {
    long a[3] = {LONG_MAX, LONG_MAX, LONG_MAX}, b[3] = {LONG_MIN, LONG_MIN, LONG_MIN};
    for (int k = 0; k < 3; ++k) {
      long c[3];
      cell_of(vertex(to, to.faces[3 * f + k]), c);
      for (int i = 0; i < 3; ++i) a[i] = std::min(a[i], c[i]), b[i] = std::max(b[i], c[i]);
    }
    for (long x = a[0]; x <= b[0]; ++x)
      for (long y = a[1]; y <= b[1]; ++y)
        for (long z = a[2]; z <= b[2]; ++z) grid[index(x, y, z)].push_back(f);
  }
  double worst = 0;
  for (const V3& p : points) {
    long c[3];
    cell_of(p, c);
    double best = INFINITY;
    if (c[0] >= 1 && c[1] >= 1 && c[2] >= 1 && c[0] + 1 < n[0] && c[1] + 1 < n[1] && c[2] + 1 < n[2])
      for (long x = c[0] - 1; x <= c[0] + 1; ++x)
        for (long y = c[1] - 1; y <= c[1] + 1; ++y)
          for (long z = c[2] - 1; z <= c[2] + 1; ++z)
            for (uint32_t f : grid[index(x, y, z)]) best = std::min(best, distance(p, f));
    if (best > cell)
      for (uint32_t f = 0; f < to.face_count(); ++f) best = std::min(best, distance(p, f));
    worst = std::max(worst, best);
  }
  return worst;
}

// The symmetric distance over lattice points `step` apart: at most the true one, and at least
// the true one minus `step` (every surface point lies within step of a lattice point and the
// distance to a surface is 1-Lipschitz).
double sampled_hausdorff(const Mesh& a, const Mesh& b, double step) {
  return std::max(farthest_point_distance(surface_points(a, step), b, 8), farthest_point_distance(surface_points(b, step), a, 8));
}

// The lattice step that puts about `budget` points on a mesh's faces, and at least `finest`.
double step_for(const Mesh& m, double budget, double finest) {
  double sum = 0;
  for (size_t f = 0; f < m.face_count(); ++f) {
    const V3 a = vertex(m, m.faces[3 * f]), b = vertex(m, m.faces[3 * f + 1]), c = vertex(m, m.faces[3 * f + 2]);
    sum += std::max({dot(sub(b, a), sub(b, a)), dot(sub(c, b), sub(c, b)), dot(sub(a, c), sub(a, c))}) / 2;
  }
  return std::max(finest, std::sqrt(sum / budget));
}

Mesh in_bins(const QuantizedMesh& q) {
  Mesh m;
  m.positions.assign(q.coords.begin(), q.coords.end());
  m.faces = q.faces;
  return m;
}

// --- base64 and the geometry codec -----------------------------------------------------------

TEST(Base64, RoundTripsEveryLengthAndRefusesForeignCharacters) {
  std::string bytes;
  for (int n = 0; n < 40; ++n) {
    EXPECT_EQ(base64_decode(base64_encode(bytes)), bytes) << n;
    EXPECT_EQ(base64_encode(bytes).size(), (bytes.size() + 2) / 3 * 4);
    bytes.push_back(char(n * 37 + 11));
  }
  EXPECT_EQ(base64_encode("Man"), "TWFu");
  EXPECT_EQ(base64_encode("Ma"), "TWE=");
  EXPECT_FALSE(base64_decode("TW*u"));
}

TEST(QuantizedMeshCodec, RoundTripsWithTheWindingAndRefusesDamagedBytes) {
  std::mt19937 rng(7);
  std::vector<QuantizedMesh> meshes = {testing::lattice_sphere(8, 12), testing::grid(5), testing::single_triangle(), QuantizedMesh{}};
  for (int i = 0; i < 20; ++i) meshes.push_back(testing::random_mesh(rng));
  for (const QuantizedMesh& m : meshes) {
    const std::string bytes = encode_quantized_mesh(m);
    const QuantizedMesh back = decode_quantized_mesh(bytes, "test");
    EXPECT_EQ(back.coords, m.coords);
    EXPECT_EQ(back.bins, m.bins);
    EXPECT_TRUE(same_triangles(back, m, true)) << testing::to_string(m);
    if (m.face_count() > 0) {
      EXPECT_LT(bytes.size(), 128 + 6 * m.vertex_count() + 12 * m.face_count()) << "the raw arrays and a constant";
    }
  }
  const std::string good = encode_quantized_mesh(testing::lattice_sphere(8, 12));
  EXPECT_THROW(decode_quantized_mesh(good.substr(0, good.size() - 5), "test"), MeshError) << "truncated";
  EXPECT_THROW(decode_quantized_mesh("EBQ1", "test"), MeshError);
  std::string huge = good;
  huge[8] = huge[9] = huge[10] = char(0xff);  // 16 M faces claimed in a few hundred bytes
  try {
    decode_quantized_mesh(huge, "the kept mesh of x");
    FAIL() << "accepted a face count the bytes cannot hold";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("the kept mesh of x"), std::string::npos) << e.what();
  }
}

// --- surface_hausdorff -----------------------------------------------------------------------

TEST(SurfaceHausdorff, KnownDistancesAreBracketed) {
  const Mesh grid = in_bins(testing::grid(4));
  Mesh lifted = grid;
  for (size_t i = 2; i < lifted.positions.size(); i += 3) lifted.positions[i] += 0.3f;
  HausdorffBounds d = surface_hausdorff(grid, grid);
  EXPECT_EQ(d.lower, 0);
  EXPECT_LE(d.upper, 0.05);
  d = surface_hausdorff(grid, lifted);
  EXPECT_NEAR(d.lower, 0.3, 1e-5);
  EXPECT_LE(d.upper, 0.3 + 0.05 + 1e-6);
  // One square, two triangulations: the same surface.
  Mesh a, b;
  a.positions = b.positions = {0, 0, 0, 100, 0, 0, 100, 100, 0, 0, 100, 0};
  a.faces = {0, 1, 2, 0, 2, 3};
  b.faces = {0, 1, 3, 1, 2, 3};
  d = surface_hausdorff(a, b);
  EXPECT_LE(d.upper, 0.05 + 1e-9);
  // A vertex of a sphere pulled out by 12 bins.
  const Mesh sphere = in_bins(testing::lattice_sphere(8, 12));
  Mesh spiked = sphere;
  spiked.positions[2] += 12;  // the north pole, on +z
  d = surface_hausdorff(sphere, spiked);
  EXPECT_NEAR(d.lower, 12, 1e-4) << "the spike's tip is 12 bins above the pole, nearest the sphere there";
  EXPECT_LE(d.upper, d.lower + 0.05 + 1e-9);
  d = surface_hausdorff(sphere, spiked, {.tolerance = 0.05, .stop_above = 3});
  EXPECT_GT(d.lower, 3);
  EXPECT_TRUE(std::isinf(d.upper)) << "stopped once it knew: farther than 3";
  EXPECT_TRUE(std::isinf(surface_hausdorff(sphere, Mesh{}).lower));
  EXPECT_EQ(surface_hausdorff(Mesh{}, Mesh{}).upper, 0);
}

TEST(SurfaceHausdorff, AgreesWithABruteForceOnRandomPairs) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> jitter(-2, 2);
  for (int i = 0; i < 6; ++i) {
    const Mesh a = in_bins(testing::random_mesh(rng, 6));
    if (a.face_count() == 0) continue;
    Mesh b = a;
    for (float& x : b.positions) x += jitter(rng);
    if (i % 3 == 0) b.faces.resize(3 * (b.face_count() / 2));  // half the faces gone
    if (b.face_count() == 0) continue;
    const HausdorffBounds d = surface_hausdorff(a, b);
    const double step = 2.0, sampled = sampled_hausdorff(a, b, step);
    EXPECT_LE(sampled, d.upper + 1e-6) << i;
    EXPECT_GE(sampled, d.lower - step - 1e-6) << i;
    EXPECT_LE(d.upper - d.lower, 0.05 + 1e-9) << i;
  }
}

// --- prep ------------------------------------------------------------------------------------

// A figure: a sphere body with a box limb, positions in units of one bin after prep's
// normalization (longest side 2 * 0.95 of 512 bins: 486.4 bins).
Mesh figure(double limb_x = 0, double bend = 0, double jitter = 0, bool mirror = false) {
  Mesh m;
  const QuantizedMesh body = testing::lattice_sphere(10, 16);  // centre 255.5, radius 250
  const double s = 486.4 / 500.0;
  for (size_t v = 0; v < body.vertex_count(); ++v) {
    double x = (body.coords[3 * v] - 255.5) * s, y = (body.coords[3 * v + 1] - 255.5) * s, z = (body.coords[3 * v + 2] - 255.5) * s;
    if (z > 0) x += bend * z / 243.2;  // the top half leans over: a pose, same topology
    m.positions.insert(m.positions.end(), {float(x), float(y), float(z)});
  }
  m.faces = body.faces;
  // The limb: a box 40 x 40 x 120 poking out of the body's side at x = 150..190, inside the box.
  const uint32_t base = uint32_t(m.vertex_count());
  for (int k = 0; k < 8; ++k)
    m.positions.insert(m.positions.end(), {float(150 + limb_x + 40 * (k & 1)), float(-20 + 40 * (k >> 1 & 1)), float(-60 + 120 * (k >> 2))});
  const uint32_t box[] = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  for (uint32_t i : box) m.faces.push_back(base + i);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  if (jitter > 0)
    for (float& x : m.positions) x = float(x + u(rng));
  if (mirror)
    for (size_t i = 0; i < m.positions.size(); i += 3) m.positions[i] = -m.positions[i];
  return m;
}

std::vector<json> jsonl(const std::string& path) {
  std::vector<json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) out.push_back(json::parse(line));
  return out;
}

TEST(PrepDedupe, SameTopologyVariantsAndMirrorImagesAreKeptRequantizedCopiesDropped) {
  const std::string dir = testing::scratch("dedupe-variants"), in = dir + "/in", out = dir + "/out";
  fs::create_directories(in);
  write_obj(in + "/a_figure.obj", figure());
  write_obj(in + "/b_copy.obj", figure());
  write_obj(in + "/c_requantized.obj", figure(0, 0, 0.2));  // every coordinate moved by up to 0.2 bins
  write_obj(in + "/d_limb_moved.obj", figure(5));            // the limb 5 bins to the side
  write_obj(in + "/e_pose.obj", figure(0, 4));               // the top leans by up to 4 bins
  write_obj(in + "/f_mirrored.obj", figure(0, 0, 0, true));  // the limb on the other side
  const auto r = testing::run_cli("prep --quiet --points 64 --input " + in + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  std::map<std::string, json> dropped;
  for (const json& f : jsonl(out + "/failures.jsonl")) dropped[f.at("uid")] = f;
  std::set<std::string> kept;
  for (const json& s : jsonl(out + "/samples.jsonl")) kept.insert(s.at("uid"));
  EXPECT_EQ(kept, (std::set<std::string>{"a_figure.obj", "d_limb_moved.obj", "e_pose.obj", "f_mirrored.obj"}));
  ASSERT_EQ(dropped.size(), 2u) << r.output;
  EXPECT_EQ(dropped["b_copy.obj"].at("duplicate"), "exact");
  EXPECT_EQ(dropped["b_copy.obj"].at("reason"), "exact duplicate of a_figure.obj");
  const json& near = dropped["c_requantized.obj"];
  EXPECT_EQ(near.at("duplicate"), "near");
  EXPECT_LE(near.at("hausdorff_bins").get<double>(), 1.5);
  EXPECT_EQ(near.at("reason").get<std::string>().rfind("near duplicate of a_figure.obj (symmetric Hausdorff distance ", 0), 0u)
      << near.dump();
  // The moved limb and the pose were candidates (same faces, the same moments within 2 bins)
  // and are farther than the threshold; the run says why nothing else was dropped.
  const auto quantized = [&](const std::string& name) {
    return prepare_mesh(load_mesh(in + "/" + name, {.keep_attributes = false}), {0.95, 512, OrientMode::Outward}).quantized;
  };
  for (const char* name : {"d_limb_moved.obj", "e_pose.obj"}) {
    EXPECT_TRUE(same_shape(shape_signature(quantized(name)), shape_signature(quantized("a_figure.obj")))) << name;
    EXPECT_GT(sampled_hausdorff(in_bins(quantized(name)), in_bins(quantized("a_figure.obj")), 1.0), 2.5) << name;
  }
  EXPECT_LE(sampled_hausdorff(in_bins(quantized("c_requantized.obj")), in_bins(quantized("a_figure.obj")), 1.0),
            near.at("hausdorff_bins").get<double>() + 1e-6);
}

// The corpora (the development one, and the second and third when present): every near drop's
// two meshes are re-prepared from their files and their distance re-computed by brute force:
// within the threshold, and within the line's own figure.
TEST(PrepDedupe, EveryNearDropOfTheCorporaIsWithinTheThreshold) {
  IsolationOptions isolation;
  isolation.worker_command = {(fs::path(EDGEBENCH_CLI).parent_path() / "edgebench-load-worker").string()};
  const MeshLoader loader(isolation);
  size_t corpora = 0, near_drops = 0;
  for (const std::string& corpus : {std::string(EDGEBENCH_CORPUS), std::string(EDGEBENCH_CORPUS) + "2", std::string(EDGEBENCH_CORPUS) + "3"}) {
    if (!fs::is_directory(corpus)) continue;
    ++corpora;
    const std::string out = testing::scratch("dedupe-corpus-" + std::to_string(corpora));
    fs::remove_all(out);
    const auto r = testing::run_cli("prep --quiet --points 64 --input " + corpus + " --out " + out);
    ASSERT_LE(r.code, 3) << r.output;
    std::map<std::string, json> sample_of;
    for (const json& s : jsonl(out + "/samples.jsonl"))
      if (s.at("variant") == 0) sample_of[s.at("uid")] = s;
    double worst = 0;
    for (const json& f : jsonl(out + "/failures.jsonl")) {
      if (f.value("duplicate", "") != "near") continue;
      ++near_drops;
      const std::string reason = f.at("reason"), of = reason.substr(18, reason.find(" (symmetric") - 18);
      ASSERT_TRUE(sample_of.count(of)) << reason;
      auto prepared = [&](const std::string& path) {
        return prepare_mesh(loader.load(path, {.keep_attributes = false}), {0.95, 512, OrientMode::Outward}).quantized;
      };
      const QuantizedMesh dropped = prepared(f.at("path")), kept = prepared(sample_of[of].at("path"));
      char hash[17];
      std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(content_hash(kept)));
      ASSERT_EQ(hash, sample_of[of].at("content_hash").get<std::string>()) << "re-prepared as prep did: " << of;
      // About 100k points per surface: a lattice at most a few bins apart on the largest meshes
      // (a lower estimate of the distance: it must still be within the threshold).
      const Mesh a = in_bins(dropped), b = in_bins(kept);
      const double d = sampled_hausdorff(a, b, std::max(step_for(a, 1e5, 0.5), step_for(b, 1e5, 0.5)));
      EXPECT_LE(d, 1.5) << f.dump();
      EXPECT_LE(d, f.at("hausdorff_bins").get<double>() + 1e-6) << f.dump();
      worst = std::max(worst, d);
    }
    std::printf("%s: near drops re-measured, largest %.3f bins\n", corpus.c_str(), worst);
  }
  ASSERT_GT(corpora, 0u) << "no corpus: run scripts/fetch-corpus.sh";
  EXPECT_GT(near_drops, 10u) << "the corpora hold re-exported copies";
}

// dedupe_against: a second dataset deduplicated against a first gives the samples and drops one
// run over both gives (the same meshes kept, each drop naming the same mesh).
TEST(PrepDedupe, TwoRunsWithDedupeAgainstGiveTheSamplesOfOneRun) {
  const std::string corpus = EDGEBENCH_CORPUS;
  ASSERT_TRUE(fs::is_directory(corpus)) << "development corpus missing: run scripts/fetch-corpus.sh";
  const std::string dir = testing::scratch("dedupe-against");
  std::vector<std::string> lines;
  for (const auto& e : fs::recursive_directory_iterator(corpus)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".obj" || ext == ".ac" || ext == ".3ds" || ext == ".ase" || ext == ".b3d"))
      lines.push_back(fs::absolute(e.path()).string() + "\t" + fs::relative(e.path(), corpus).string());
  }
  std::sort(lines.begin(), lines.end());
  ASSERT_GT(lines.size(), 400u);
  auto manifest = [&](const std::string& name, size_t from, size_t to) {
    std::ofstream m(dir + "/" + name);
    for (size_t i = from; i < to; ++i) m << lines[i] << "\n";
    return dir + "/" + name;
  };
  const size_t half = lines.size() / 2;
  const std::string first = manifest("first.txt", 0, half), second = manifest("second.txt", half, lines.size()),
                    both = manifest("both.txt", 0, lines.size());
  std::ofstream(dir + "/against.json") << json{{"dedupe_against", json::array({dir + "/A"})}}.dump();
  ASSERT_EQ(testing::run_cli("prep --quiet --points 64 --input " + first + " --out " + dir + "/A").code, 0);
  const auto b = testing::run_cli("prep --quiet --points 64 --input " + second + " --out " + dir + "/B --config " + dir + "/against.json");
  ASSERT_EQ(b.code, 0) << b.output;
  ASSERT_EQ(testing::run_cli("prep --quiet --points 64 --input " + both + " --out " + dir + "/C").code, 0);
  auto samples = [&](const std::string& out) {
    std::set<std::pair<std::string, std::string>> s;
    for (const json& j : jsonl(out + "/samples.jsonl")) s.emplace(j.at("uid").get<std::string>(), j.at("content_hash").get<std::string>());
    return s;
  };
  auto drops = [&](const std::string& out) {
    std::map<std::string, std::string> d;
    for (const json& j : jsonl(out + "/failures.jsonl"))
      if (j.at("stage") == "dedupe") {
        std::string reason = j.at("reason");
        const std::string in_a = " (in " + dir + "/A)";
        if (const size_t at = reason.find(in_a); at != std::string::npos) reason.erase(at, in_a.size());
        d[j.at("uid")] = reason;
      }
    return d;
  };
  auto ab = samples(dir + "/A");
  const auto sb = samples(dir + "/B");
  ab.insert(sb.begin(), sb.end());
  EXPECT_EQ(ab, samples(dir + "/C"));
  auto dab = drops(dir + "/A");
  const auto db = drops(dir + "/B");
  dab.insert(db.begin(), db.end());
  EXPECT_EQ(dab, drops(dir + "/C"));
  size_t against_a = 0;
  for (const json& j : jsonl(dir + "/B/failures.jsonl"))
    against_a += j.at("reason").get<std::string>().find(" (in " + dir + "/A)") != std::string::npos;
  EXPECT_GT(against_a, 0u) << "the second half holds copies of the first half's meshes";
  // A folder that is not a finished prep output is refused before anything is written.
  std::ofstream(dir + "/bad.json") << json{{"dedupe_against", json::array({dir + "/nowhere"})}}.dump();
  const auto bad = testing::run_cli("prep --quiet --input " + second + " --out " + dir + "/D --config " + dir + "/bad.json");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.output.find("dedupe_against: " + dir + "/nowhere is not a finished prep output"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir + "/D/run.json"));
}

}  // namespace
}  // namespace edgebench
