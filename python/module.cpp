// The `edgebench._core` extension: tokenizer, detokenizer, grammar, sampling and statistics on
// numpy arrays. Inputs are read in place through their strides (any dtype of the right kind,
// C-contiguous or not); long calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <optional>

#include "edgebench/core/clean.h"
#include "edgebench/core/version.h"
#include "edgebench/load/load.h"
#include "edgebench/load/load_isolated.h"
#include "edgebench/core/quantize.h"
#include "edgebench/core/sample.h"
#include "edgebench/metrics/geometry.h"
#include "edgebench/metrics/set_metrics.h"
#include "edgebench/tokenizer/grammar.h"
#include "edgebench/tokenizer/tokenizer.h"

namespace py = pybind11;
using namespace edgebench;

namespace {

TokenizerKind tokenizer_kind(const std::string& name) {
  auto k = parse_tokenizer_name(name);
  if (!k) throw py::value_error(unknown_tokenizer_message(name));
  return *k;
}

void require_shape(const py::array& a, const char* name, py::ssize_t cols) {
  if (a.ndim() != 2 || a.shape(1) != cols)
    throw py::type_error(std::string(name) + " must have shape (N, " + std::to_string(cols) + "), got ndim " +
                         std::to_string(a.ndim()) + (a.ndim() >= 2 ? ", shape[1] " + std::to_string(a.shape(1)) : ""));
}

// Reads a (N, 3) array of any real dtype through its strides.
template <typename T>
void read_rows(const py::array& a, std::vector<T>& out) {
  out.resize(size_t(a.shape(0)) * 3);
  auto copy = [&](auto typed) {
    auto r = typed.template unchecked<2>();
    for (py::ssize_t i = 0; i < r.shape(0); ++i)
      for (py::ssize_t k = 0; k < 3; ++k) out[size_t(i) * 3 + size_t(k)] = T(r(i, k));
  };
  const auto kind = a.dtype().kind();
  if (kind == 'f' && a.itemsize() == 4) return copy(py::array_t<float>(a));
  if (kind == 'f' && a.itemsize() == 8) return copy(py::array_t<double>(a));
  if (kind == 'i' && a.itemsize() == 4) return copy(py::array_t<int32_t>(a));
  if (kind == 'i' && a.itemsize() == 8) return copy(py::array_t<int64_t>(a));
  if (kind == 'u' && a.itemsize() == 4) return copy(py::array_t<uint32_t>(a));
  if (kind == 'u' && a.itemsize() == 2) return copy(py::array_t<uint16_t>(a));
  throw py::type_error("unsupported dtype " + std::string(py::str(a.dtype())));
}

// Positions (any float dtype, kept at double precision when T is double) and faces, checked.
template <typename T>
void read_mesh_arrays(const py::array& vertices, const py::array& faces, std::vector<T>& positions,
                      std::vector<uint32_t>& face_indices) {
  require_shape(vertices, "vertices", 3);
  require_shape(faces, "faces", 3);
  if (vertices.dtype().kind() != 'f') throw py::type_error("vertices must be a float array");
  if (faces.dtype().kind() != 'i' && faces.dtype().kind() != 'u') throw py::type_error("faces must be an integer array");
  read_rows(vertices, positions);
  std::vector<int64_t> f;
  read_rows(faces, f);
  const size_t vertex_count = positions.size() / 3;
  face_indices.resize(f.size());
  for (size_t i = 0; i < f.size(); ++i) {
    if (f[i] < 0 || size_t(f[i]) >= vertex_count)
      throw py::value_error("face index " + std::to_string(f[i]) + " out of range (" + std::to_string(vertex_count) + " vertices)");
    face_indices[i] = uint32_t(f[i]);
  }
  for (T x : positions)
    if (!std::isfinite(x)) throw py::value_error("vertices contain NaN or infinity");
}

Mesh mesh_from_arrays(const py::array& vertices, const py::array& faces) {
  Mesh m;
  read_mesh_arrays(vertices, faces, m.positions, m.faces);
  return m;
}

// The input of a tokenizer with its own preparation (AMT, BPT, DeepMesh) straight from the
// arrays, in float64 as the public Python code computes: they normalize themselves, so
// `normalize` does not apply.
QuantizedMesh own_input_from_arrays(TokenizerKind kind, const py::array& vertices, const py::array& faces) {
  std::vector<double> positions;
  std::vector<uint32_t> face_indices;
  read_mesh_arrays(vertices, faces, positions, face_indices);
  py::gil_scoped_release release;
  return own_input(kind, positions, face_indices);
}

// normalize=False promises coordinates in [-1, 1]; anything outside is an error, not a clamp.
void require_unit_cube(const Mesh& m) {
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (m.positions[i] < -1.0f || m.positions[i] > 1.0f)
      throw py::value_error("vertex " + std::to_string(i / 3) + " has coordinate " + std::to_string(m.positions[i]) +
                            " outside [-1, 1]: normalize=False expects normalized input (or use normalize=True)");
}

std::vector<int32_t> tokens_from(const py::array& a) {
  if (a.ndim() != 1) throw py::type_error("tokens must be a 1-D integer array");
  if (a.dtype().kind() != 'i' && a.dtype().kind() != 'u') throw py::type_error("tokens must be integers");
  const auto wide = py::array_t<int64_t, py::array::forcecast>(a);  // keeps the converted data alive
  auto t = wide.unchecked<1>();
  std::vector<int32_t> out(size_t(t.shape(0)));
  for (py::ssize_t i = 0; i < t.shape(0); ++i) {
    const int64_t v = t(i);
    out[size_t(i)] = v < INT32_MIN ? INT32_MIN : v > INT32_MAX ? INT32_MAX : int32_t(v);  // still out of range
  }
  return out;
}

OrientMode orient_mode(const std::string& name) {
  const auto mode = parse_orient_mode(name);
  if (!mode) throw py::value_error("orient must be one of " + std::string(kOrientModes) + ", not '" + name + "'");
  return *mode;
}

PreparedMesh prepare(const py::array& vertices, const py::array& faces, int bins, bool normalize, double bound,
                     OrientMode orient) {
  Mesh m = mesh_from_arrays(vertices, faces);
  if (!normalize) require_unit_cube(m);
  py::gil_scoped_release release;
  if (normalize) return prepare_mesh(std::move(m), {bound, bins, orient});
  PreparedMesh p;
  p.clean = clean_mesh(m);
  if (orient != OrientMode::Keep) p.flipped_by_orient = orient_mesh(m, orient).flipped_faces;
  p.welded = m;
  p.quantized = quantize_mesh(m, bins, &p.requantize);
  if (orient == OrientMode::Outward && quantization_merged(p.requantize))
    p.flipped_after_quantization = turn_closed_components_outward(p.quantized);
  return p;
}

// The mesh a tokenizer encodes, from the caller's arrays (docs/TOKENIZERS.md, normalize).
QuantizedMesh tokenizer_input_from_arrays(TokenizerKind kind, const py::array& vertices, const py::array& faces, int bins,
                                          bool normalize, double bound, OrientMode orient = OrientMode::Keep) {
  if (prepares_own_input(kind)) return own_input_from_arrays(kind, vertices, faces);
  return tokenizer_input(kind, prepare(vertices, faces, bins, normalize, bound, orient));
}

py::array tokenize_py(const py::array& vertices, const py::array& faces, const std::string& tokenizer, int bins,
                      bool normalize, bool bos_eos, const std::string& dtype, double bound, const std::string& orient) {
  const TokenizerKind kind = tokenizer_kind(tokenizer);
  if (dtype != "int16" && dtype != "int32") throw py::value_error("dtype must be 'int16' or 'int32'");
  TokenizedMesh t;
  try {
    const QuantizedMesh input = tokenizer_input_from_arrays(kind, vertices, faces, bins, normalize, bound, orient_mode(orient));
    py::gil_scoped_release release;
    t = encode_mesh(kind, input);
  } catch (const MeshError& e) {
    throw py::value_error(e.what());
  }
  if (bos_eos) {
    t.tokens.insert(t.tokens.begin(), token::kBos);
    t.tokens.push_back(token::kEos);
  }
  if (dtype == "int16") return py::array_t<int16_t>(py::ssize_t(t.tokens.size()), std::vector<int16_t>(t.tokens.begin(), t.tokens.end()).data());
  return py::array_t<int32_t>(py::ssize_t(t.tokens.size()), t.tokens.data());
}

py::tuple detokenize_py(const py::array& tokens, const std::string& tokenizer, int bins, bool strict) {
  const std::vector<int32_t> t = tokens_from(tokens);
  const TokenizerKind kind = tokenizer_kind(tokenizer);
  DecodeResult d;
  {
    py::gil_scoped_release release;
    d = detokenize(kind, t, bins);
  }
  if (strict && !d.ok())
    throw py::value_error("invalid sequence at token " + std::to_string(d.error->index) + ": " + d.error->reason +
                          " (" + std::to_string(d.mesh.face_count()) + " faces decoded before it; strict=False keeps them)");
  const Mesh m = dequantize_mesh(d.mesh);
  py::array_t<float> v({py::ssize_t(m.vertex_count()), py::ssize_t(3)}, m.positions.data());
  py::array_t<int32_t> f({py::ssize_t(m.face_count()), py::ssize_t(3)});
  for (size_t i = 0; i < m.faces.size(); ++i) f.mutable_data()[i] = int32_t(m.faces[i]);
  return py::make_tuple(v, f);
}

py::dict validate_py(const py::array& tokens, int bins, bool require_bos_eos, const std::string& tokenizer) {
  const std::vector<int32_t> t = tokens_from(tokens);
  const TokenizerKind kind = tokenizer_kind(tokenizer);
  const PatchCode* code = patch_code_of(kind);
  const ValidationResult r = code ? validate_patch_sequence(*code, t, require_bos_eos)
                             : kind == TokenizerKind::EdgeRunnerCompact ? validate_compact_sequence(t, require_bos_eos)
                                                                        : validate_sequence(t, bins, require_bos_eos);
  py::dict out;
  out["valid"] = r.valid;
  out["error_index"] = r.valid ? py::object(py::none()) : py::object(py::int_(r.error_index));
  out["reason"] = r.reason;
  out["faces"] = r.faces;
  out["subsequences"] = r.subsequences;
  out["decodable"] = r.valid && r.faces > 0;
  return out;
}

// max_faces None: no upper bound. Bad bounds: std::invalid_argument, which pybind11 raises as ValueError.
FaceBounds face_bounds(size_t min_faces, const std::optional<size_t>& max_faces) {
  const FaceBounds b{min_faces, max_faces.value_or(SIZE_MAX)};
  check_face_bounds(b);
  return b;
}

// Each prefix through a fresh grammar made by `make(expect_bos)`, its mask written to row b.
template <class MakeGrammar>
py::array allowed_rows(const std::vector<std::vector<int32_t>>& seqs, int vocab, MakeGrammar make) {
  py::array_t<bool> out({py::ssize_t(seqs.size()), py::ssize_t(vocab)});
  bool* data = out.mutable_data();
  py::gil_scoped_release release;
  std::vector<uint8_t> mask(static_cast<size_t>(vocab));
  for (size_t b = 0; b < seqs.size(); ++b) {
    // A prefix that starts with BOS is checked from BOS; one without it as a bare sequence.
    auto g = make(seqs[b].empty() || seqs[b][0] == token::kBos);
    bool dead = false;
    for (int32_t t : seqs[b]) dead = dead || !g.step(t);
    if (dead) std::fill(mask.begin(), mask.end(), uint8_t(0));  // an invalid prefix allows nothing
    else g.allowed_mask(mask);
    for (int k = 0; k < vocab; ++k) data[b * size_t(vocab) + size_t(k)] = mask[size_t(k)] != 0;
  }
  return out;
}

py::array batch_allowed(const std::vector<py::array>& prefixes, int bins, size_t min_faces, std::optional<size_t> max_faces,
                        const std::string& tokenizer) {
  const FaceBounds bounds = face_bounds(min_faces, max_faces);
  const TokenizerKind kind = tokenizer_kind(tokenizer);
  std::vector<std::vector<int32_t>> seqs;
  for (const auto& p : prefixes) seqs.push_back(tokens_from(p));
  if (const PatchCode* code = patch_code_of(kind))
    return allowed_rows(seqs, PatchGrammar(*code).vocabulary_size(), [&](bool bos) { return PatchGrammar(*code, bos, bounds); });
  if (kind == TokenizerKind::EdgeRunnerCompact)
    return allowed_rows(seqs, CompactGrammar().vocabulary_size(), [&](bool bos) { return CompactGrammar(bos, bounds); });
  return allowed_rows(seqs, token::kCoord0 + bins, [&](bool bos) { return Grammar(bins, bos, bounds); });
}

py::dict stats_py(const py::array& vertices, const py::array& faces, const std::string& tokenizer, int bins, bool normalize) {
  const TokenizerKind kind = tokenizer_kind(tokenizer);
  QuantizedMesh input;
  TokenizedMesh t;
  try {
    input = tokenizer_input_from_arrays(kind, vertices, faces, bins, normalize, 0.95);
    t = encode_mesh(kind, input);
  } catch (const MeshError& e) {
    throw py::value_error(e.what());
  }
  const SequenceStats q = sequence_stats(kind, t, input);
  py::dict out;
  out["faces"] = t.faces;
  out["vertices"] = t.vertices;
  out["tokens"] = t.tokens.size();
  out["subsequences"] = t.subsequences;
  out["flipped_faces"] = t.flipped_faces;
  out["compression_ratio"] = q.compression_ratio;
  out["tokens_per_face"] = q.tokens_per_face;
  out["roundtrip_exact"] = q.roundtrip_exact;
  out["orientation_preserved"] = q.orientation_preserved ? py::object(py::bool_(*q.orientation_preserved)) : py::object(py::none());
  return out;
}

py::array sample_points_py(const py::array& vertices, const py::array& faces, size_t n, uint64_t seed) {
  Mesh m = mesh_from_arrays(vertices, faces);
  std::vector<float> pts;
  {
    py::gil_scoped_release release;
    pts = sample_surface(m, n, seed);
  }
  return py::array_t<float>({py::ssize_t(n), py::ssize_t(6)}, pts.data());
}

// The loader helper: $EDGEBENCH_LOAD_WORKER, else edgebench-load-worker beside this module
// (the build tree and `pip install .` both put it there). Empty when there is none.
std::string find_load_worker() {
  if (const char* env = std::getenv("EDGEBENCH_LOAD_WORKER"); env && *env) return env;
  Dl_info info{};
  if (!dladdr(reinterpret_cast<void*>(&find_load_worker), &info) || !info.dli_fname) return {};
  const auto worker = std::filesystem::path(info.dli_fname).parent_path() / "edgebench-load-worker";
  std::error_code ec;
  return std::filesystem::exists(worker, ec) ? worker.string() : std::string();
}

const MeshLoader& python_loader() {
  static const std::string worker = find_load_worker();
  if (worker.empty())
    throw std::runtime_error("edgebench-load-worker is not beside the edgebench module; set EDGEBENCH_LOAD_WORKER "
                             "to its path, or pass isolated=False to load in this process");
  static const MeshLoader loader(IsolationOptions{.worker_command = {worker}});
  return loader;
}

py::tuple load_mesh_py(const std::string& path, bool isolated) {
  Mesh m;
  try {
    const MeshLoader* loader = isolated ? &python_loader() : nullptr;
    py::gil_scoped_release release;
    m = loader ? loader->load(path, {.keep_attributes = false}) : load_mesh(path, {.keep_attributes = false});
  } catch (const MeshError& e) {
    throw py::value_error(e.what());
  }
  py::array_t<float> v({py::ssize_t(m.vertex_count()), py::ssize_t(3)}, m.positions.data());
  py::array_t<int32_t> f({py::ssize_t(m.face_count()), py::ssize_t(3)});
  for (size_t i = 0; i < m.faces.size(); ++i) f.mutable_data()[i] = int32_t(m.faces[i]);
  return py::make_tuple(v, f);
}

// A mesh as (vertices, faces), or a point cloud as an (n, 6) array (xyz + normal).
struct Surface {
  std::optional<Mesh> mesh;
  std::vector<float> cloud;
};

Surface surface_from(const py::object& o, const char* name) {
  Surface s;
  if (py::isinstance<py::tuple>(o) || py::isinstance<py::list>(o)) {
    const auto t = o.cast<py::sequence>();
    if (t.size() != 2) throw py::type_error(std::string(name) + " must be (vertices, faces) or an (n, 6) point array");
    s.mesh = mesh_from_arrays(t[0].cast<py::array>(), t[1].cast<py::array>());
    return s;
  }
  const auto a = o.cast<py::array>();
  require_shape(a, name, 6);
  if (a.dtype().kind() != 'f') throw py::type_error(std::string(name) + " points must be floats");
  const auto f = py::array_t<float, py::array::forcecast | py::array::c_style>(a);
  s.cloud.assign(f.data(), f.data() + f.size());
  return s;
}

py::dict map_dict(const Similarity& s) {
  py::dict d;
  d["center"] = py::make_tuple(s.center[0], s.center[1], s.center[2]);
  d["scale"] = s.scale;
  return d;
}

py::array_t<float> cloud_array(const std::vector<float>& c) {
  return py::array_t<float>({py::ssize_t(c.size() / 6), py::ssize_t(6)}, c.data());
}

// A set of clouds: an array (shapes, points, 3 or 6) or a sequence of (points, 3 or 6) arrays.
std::vector<PointCloud> clouds_from(const py::object& o, const char* name) {
  std::vector<PointCloud> out;
  auto take = [&](const py::array& a, size_t index) {
    if (a.ndim() != 2 || (a.shape(1) != 3 && a.shape(1) != 6) || a.dtype().kind() != 'f')
      throw py::value_error(std::string(name) + "[" + std::to_string(index) + "] must be a float (points, 3) or (points, 6) array");
    const auto f = py::array_t<double, py::array::forcecast | py::array::c_style>(a);
    const size_t n = size_t(a.shape(0)), stride = size_t(a.shape(1));
    PointCloud c(3 * n);
    for (size_t i = 0; i < n; ++i)
      for (size_t k = 0; k < 3; ++k) c[3 * i + k] = f.data()[stride * i + k];
    out.push_back(std::move(c));
  };
  if (py::isinstance<py::array>(o) && o.cast<py::array>().ndim() == 3) {
    const auto a = o.cast<py::array>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i) take(a[py::int_(i)].cast<py::array>(), size_t(i));
  } else {
    size_t i = 0;
    for (const auto& item : o.cast<py::sequence>()) take(item.cast<py::array>(), i++);
  }
  return out;
}

py::dict set_metrics_py(const py::object& generated, const py::object& references, bool emd, int jsd_resolution) {
  const std::vector<PointCloud> gen = clouds_from(generated, "generated"), ref = clouds_from(references, "references");
  if (jsd_resolution < 2) throw py::value_error("jsd_resolution must be at least 2");
  if (emd)
    for (const auto* set : {&gen, &ref})
      for (const auto& c : *set)
        if (c.size() != gen.front().size()) throw py::value_error("emd=True needs every cloud at one size");
  SetMetrics m;
  {
    py::gil_scoped_release release;
    try {
      m = set_metrics(gen, ref, {.emd = emd, .jsd_resolution = jsd_resolution});
    } catch (const std::invalid_argument& e) {
      py::gil_scoped_acquire acquire;
      throw py::value_error(e.what());
    }
  }
  py::dict d;  // PointFlow's keys, as eval-set writes them
  auto put = [&](const CoverageMmd& c, const OneNnAccuracy& a, const std::string& k) {
    d[py::str("lgan_cov-" + k)] = c.coverage, d[py::str("lgan_mmd-" + k)] = c.mmd, d[py::str("lgan_mmd_smp-" + k)] = c.mmd_smp;
    d[py::str("1-NN-" + k + "-acc")] = a.accuracy, d[py::str("1-NN-" + k + "-acc_t")] = a.accuracy_ref;
    d[py::str("1-NN-" + k + "-acc_f")] = a.accuracy_gen;
  };
  put(m.chamfer.coverage, m.chamfer.nna, "CD");
  if (m.emd) put(m.emd->coverage, m.emd->nna, "EMD");
  d["jsd"] = m.jsd;
  d["jsd_points_outside_grid"] = m.points_outside_grid;
  d["jsd_points_tied"] = m.points_tied;
  return d;
}

py::dict chamfer_py(const py::object& a, const py::object& b, const std::string& preset_name, uint64_t seed,
                    std::optional<size_t> points, const std::string& align, bool return_samples) {
  const ChamferPreset* found = find_chamfer_preset(preset_name);
  if (!found) throw py::value_error("unknown preset '" + preset_name + "' (" + chamfer_preset_names() + ")");
  ChamferPreset p = *found;
  if (points && *points != p.points) p.points = *points, p.name += "-custom";  // as eval and metrics chamfer name it
  Surface sa = surface_from(a, "a"), sb = surface_from(b, "b");
  if (sa.mesh.has_value() != sb.mesh.has_value()) throw py::type_error("a and b must both be meshes or both point arrays");
  if (align != "none" && align != "bbox") throw py::value_error("align must be 'none' or 'bbox', not '" + align + "'");
  if (!sa.mesh && align != "none") throw py::value_error("align applies to meshes; point arrays are compared as given");
  MeshScores m;
  {
    py::gil_scoped_release release;
    if (sa.mesh) {
      clean_mesh(*sa.mesh);
      clean_mesh(*sb.mesh);
      m = score_meshes(*sa.mesh, *sb.mesh, p, seed, ScoreOptions{.align = align == "bbox" ? Align::BoundingBox : Align::None});
    } else {
      m.scores = compare_point_clouds(sa.cloud, sb.cloud, p);  // point arrays are compared as given
    }
  }
  const GeometryScores& g = m.scores;
  py::dict out;
  out["preset"] = p.name;
  out["align"] = align;
  // The maps applied (p' = (p - center) * scale): None for point arrays.
  out["normalization_a"] = sa.mesh ? py::object(map_dict(m.maps.pred)) : py::object(py::none());
  out["normalization_b"] = sa.mesh ? py::object(map_dict(m.maps.ref)) : py::object(py::none());
  if (return_samples && sa.mesh) {
    out["samples_a"] = cloud_array(m.samples_pred);
    out["samples_b"] = cloud_array(m.samples_ref);
  }
  // What was compared: the count sampled per mesh, or None for point arrays (compared as given).
  out["points"] = sa.mesh ? py::object(py::int_(p.points)) : py::object(py::none());
  out["points_a"] = sa.mesh ? p.points : sa.cloud.size() / 6;
  out["points_b"] = sa.mesh ? p.points : sb.cloud.size() / 6;
  out["chamfer"] = g.chamfer;
  out["chamfer_a_to_b"] = g.chamfer_ab;
  out["chamfer_b_to_a"] = g.chamfer_ba;
  out["hausdorff"] = g.hausdorff;
  out["fscore"] = g.fscore;
  out["precision"] = g.precision;
  out["recall"] = g.recall;
  out["normal_consistency"] = g.normal_consistency;
  out["normal_consistency_signed"] = g.normal_consistency_signed;
  out["ecd"] = g.ecd ? py::object(py::float_(*g.ecd)) : py::object(py::none());
  // The prediction (a) probably lies in another frame than the preset scores it in: also a
  // Python warning, as `metrics chamfer` prints one.
  out["warning"] = m.warning ? py::object(py::str(*m.warning)) : py::object(py::none());
  if (m.warning) py::module_::import("warnings").attr("warn")("edgebench.chamfer: " + *m.warning, py::module_::import("builtins").attr("UserWarning"), 2);
  out["ef1"] = g.ef1 ? py::object(py::float_(*g.ef1)) : py::object(py::none());
  return out;
}

// What every grammar class offers Python: reset, step, is_allowed, reject_reason, allowed (the
// mask as a bool array), finished, faces, vocabulary_size.
template <class G>
void add_grammar_methods(py::class_<G>& c, const char* allowed_doc) {
  c.def("reset", &G::reset)
      .def("step", &G::step, py::arg("token"), "Advance; False (state unchanged) when the token is not allowed.")
      .def("is_allowed", &G::is_allowed, py::arg("token"))
      .def("reject_reason", &G::reject_reason, py::arg("token"))
      .def("allowed", [](const G& g) {
        std::vector<uint8_t> mask(size_t(g.vocabulary_size()));
        g.allowed_mask(mask);
        py::array_t<bool> out(py::ssize_t(mask.size()));
        for (size_t i = 0; i < mask.size(); ++i) out.mutable_data()[i] = mask[i] != 0;
        return out;
      }, allowed_doc)
      .def_property_readonly("finished", &G::finished)
      .def_property_readonly("faces", &G::faces, "complete faces so far")
      .def_property_readonly("vocabulary_size", &G::vocabulary_size);
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "edgebench: EdgeRunner-family mesh tokenizers (C++), see help(edgebench)";
  m.attr("__version__") = kVersion;
  m.attr("PAD") = token::kPad;
  m.attr("BOS") = token::kBos;
  m.attr("EOS") = token::kEos;
  m.attr("N") = token::kN;
  m.attr("P") = token::kP;
  m.attr("B") = token::kB;
  m.attr("COORD0") = token::kCoord0;
  m.attr("VOCABULARY_SIZE") = token::kVocabularySize;

  m.def("tokenize", &tokenize_py, py::arg("vertices"), py::arg("faces"), py::arg("tokenizer") = "edgerunner",
        py::arg("bins") = 512, py::arg("normalize") = true, py::arg("bos_eos") = false, py::arg("dtype") = "int16",
        py::arg("bound") = 0.95, py::arg("orient") = "keep",
        "Tokenize a mesh: vertices (V, 3) float, faces (F, 3) int. Returns EdgeRunner model ids.\n"
        "normalize=True runs SPEC 1 (weld, clean, bbox-normalize to `bound`, quantize); normalize=False\n"
        "expects coordinates in [-1, 1] (ValueError otherwise, never clamped) and only cleans and\n"
        "quantizes. tokenizer='amt' always runs AMT's own preparation on the arrays, in float64\n"
        "(normalize, bound and bins do not apply). orient='consistent'|'outward' repairs the faces'\n"
        "winding after cleaning, as prep's orient stage (docs/PREP.md). docs/TOKENIZERS.md.");
  m.def("detokenize", &detokenize_py, py::arg("tokens"), py::arg("tokenizer") = "edgerunner", py::arg("bins") = 512,
        py::arg("strict") = true,
        "Decode model ids into (vertices float32 (V, 3) at bin centres, faces int32 (F, 3)).\n"
        "strict=True raises ValueError naming the first bad token; strict=False returns what decoded.");
  m.def("validate", &validate_py, py::arg("tokens"), py::arg("bins") = 512, py::arg("require_bos_eos") = false,
        py::arg("tokenizer") = "edgerunner",
        "Check a sequence against the grammar: {valid, error_index, reason, faces, subsequences, decodable}.\n"
        "tokenizer='bpt' or 'deepmesh' checks their grammar (PatchGrammar), 'edgerunner-compact' its own\n"
        "(CompactGrammar); their bins are fixed.");
  m.def("batch_allowed", &batch_allowed, py::arg("prefixes"), py::arg("bins") = 512, py::arg("min_faces") = 0,
        py::arg("max_faces") = py::none(), py::arg("tokenizer") = "edgerunner",
        "Allowed next tokens for each prefix: bool array (B, 6 + bins). A prefix that starts with\n"
        "BOS is checked from BOS, an empty one expects BOS; an invalid prefix allows nothing.\n"
        "EOS stays masked until min_faces faces are complete; after max_faces only EOS is allowed.\n"
        "tokenizer='bpt', 'deepmesh' or 'edgerunner-compact': their grammars and vocabularies (bins ignored);\n"
        "any other name: EdgeRunner's grammar (edgerunner, meto, edgerunner-opt).");
  m.def("face_count_bucket", &face_count_bucket, py::arg("faces"),
        "The face-count condition bucket of SPEC 8: 0: F <= 1000, 1: <= 2000, 2: <= 4000, 3: above.");
  m.def("face_count_bucket_range", [](int bucket) {
          const FaceCountRange r = face_count_bucket_range(bucket);
          if (r.min > r.max) throw py::value_error("face-count bucket must be 0..3, got " + std::to_string(bucket));
          return py::make_tuple(r.min, r.max == SIZE_MAX ? py::object(py::none()) : py::object(py::int_(r.max)));
        }, py::arg("bucket"),
        "(min_faces, max_faces) of a bucket (max None for the last): bounds for sampling under the\n"
        "paper's face-count condition.");
  m.def("stats", &stats_py, py::arg("vertices"), py::arg("faces"), py::arg("tokenizer") = "edgerunner",
        py::arg("bins") = 512, py::arg("normalize") = true, "Per-mesh tokenizer statistics (SPEC 5).");
  m.def("chamfer", &chamfer_py, py::arg("a"), py::arg("b"), py::arg("preset") = "mav2", py::arg("seed") = 0,
        py::arg("points") = py::none(), py::arg("align") = "none", py::arg("return_samples") = false,
        "Chamfer, Hausdorff, F-score, normal consistency (and ECD/EF1 for ndc100k) under a named preset.\n"
        "a (prediction), b (reference): meshes as (vertices, faces), sampled and mapped as the preset's\n"
        "published script does (docs/METRICS.md); or (n, 6) point arrays (xyz + normal), compared as\n"
        "given. `points` overrides the preset's count; align='bbox' maps a's box onto b's first.\n"
        "The result states the maps used (normalization_a/_b) and, with return_samples, the samples\n"
        "as scored (samples_a/_b, in the scoring frame).");
  m.def("set_metrics", &set_metrics_py, py::arg("generated"), py::arg("references"), py::arg("emd") = false,
        py::arg("jsd_resolution") = 28,
        "PointFlow's set metrics of generated shapes against references (docs/METRICS.md, eval-set): COV,\n"
        "MMD and 1-NNA with Chamfer (and exact EMD with emd=True: O(points^3) per pair), JSD on the\n"
        "clipped grid. Each set: a float array (shapes, points, 3 or 6) or a list of (points, 3|6)\n"
        "arrays, used as given (normalize them first: the JSD grid is [-0.5, 0.5]^3). Returns a dict\n"
        "under PointFlow's keys (lgan_cov-CD, lgan_mmd-CD, 1-NN-CD-acc, ..., jsd).");
  m.def("load_mesh", &load_mesh_py, py::arg("path"), py::arg("isolated") = true,
        "Load every triangle of a mesh file through assimp (node transforms applied, not welded):\n"
        "(vertices float32 (V, 3), faces int32 (F, 3)). ValueError names the file and the reason.\n"
        "isolated=True (default) loads in a helper process (edgebench-load-worker), so an importer\n"
        "crash or hang raises ValueError ('the loader helper crashed ...', 60 s budget) instead of\n"
        "ending the interpreter; isolated=False loads in this process.");
  m.def("sample_points", &sample_points_py, py::arg("vertices"), py::arg("faces"), py::arg("n"), py::arg("seed") = 0,
        "Area-uniform surface samples with face normals: float32 (n, 6).");

  auto grammar = py::class_<Grammar>(m, "Grammar", "The decoding grammar as a state machine (SPEC 2).")
      .def(py::init([](int bins, bool expect_bos, size_t min_faces, std::optional<size_t> max_faces) {
             return Grammar(bins, expect_bos, face_bounds(min_faces, max_faces));
           }),
           py::arg("bins") = 512, py::arg("expect_bos") = true, py::arg("min_faces") = 0, py::arg("max_faces") = py::none());
  add_grammar_methods(grammar, "bool array (6 + bins,): the tokens that may come next.");

  auto compact = py::class_<CompactGrammar>(m, "CompactGrammar", "edgerunner-compact's grammar as a state machine (SPEC-NOTES).")
      .def(py::init([](bool expect_bos, size_t min_faces, std::optional<size_t> max_faces) {
             return CompactGrammar(expect_bos, face_bounds(min_faces, max_faces));
           }),
           py::arg("expect_bos") = true, py::arg("min_faces") = 0, py::arg("max_faces") = py::none())
      .def_property_readonly("subsequences", &CompactGrammar::subsequences);
  add_grammar_methods(compact, "bool array (vocabulary_size,): the tokens that may come next.");

  auto patch = py::class_<PatchGrammar>(m, "PatchGrammar", "BPT's or DeepMesh's grammar as a state machine (SPEC-NOTES).")
      .def(py::init([](const std::string& tokenizer, bool expect_bos, size_t min_faces, std::optional<size_t> max_faces) {
             const PatchCode* code = patch_code_of(tokenizer_kind(tokenizer));
             if (!code) throw py::value_error("PatchGrammar takes tokenizer 'bpt' or 'deepmesh', not '" + tokenizer + "'");
             return PatchGrammar(*code, expect_bos, face_bounds(min_faces, max_faces));
           }),
           py::arg("tokenizer") = "bpt", py::arg("expect_bos") = true, py::arg("min_faces") = 0, py::arg("max_faces") = py::none())
      .def_property_readonly("patches", &PatchGrammar::patches);
  add_grammar_methods(patch, "bool array (vocabulary_size,): the tokens that may come next.");
}
