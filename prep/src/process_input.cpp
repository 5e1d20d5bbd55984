// The parallel stage of prep: one input in, its samples and failures out.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "edgebench/load/load.h"
#include "edgebench/core/npy.h"
#include "edgebench/core/orient.h"
#include "edgebench/batch/path_text.h"
#include "edgebench/load/quantized_mesh_codec.h"
#include "edgebench/core/random.h"
#include "edgebench/core/sample.h"
#include "edgebench/load/write.h"
#include "edgebench/prep/augment.h"
#include "prep_internal.h"

namespace edgebench::prep {
namespace {

// The face-count filter, or an empty string when the mesh passes.
std::string face_count_problem(const QuantizedMesh& m, const PrepConfig& c) {
  const size_t f = m.face_count();
  if (f == 0) return "empty after cleaning (no faces left)";
  if (count_zero_area_faces(m) == f) return "only zero-area faces";
  if (f < c.min_faces) return "too few faces after cleaning (" + std::to_string(f) + " < " + std::to_string(c.min_faces) + ")";
  if (f > c.max_faces) return "too many faces after cleaning (" + std::to_string(f) + " > " + std::to_string(c.max_faces) + ")";
  return {};
}

nlohmann::json optional_number(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

// What `orient` found and did, of the cleaned input before augmentation (docs/PREP.md).
nlohmann::json surface_json(const OrientReport& r, const std::string& mode, const std::optional<SelfIntersections>& si) {
  const MeshQuality& b = r.before;
  const MeshQuality& a = r.after;
  return {{"orient", mode}, {"flipped_faces", r.flipped_faces}, {"components", a.components},
          {"closed_components", a.closed_components}, {"outward_closed_components_before", b.outward_closed_components},
          {"outward_closed_components", a.outward_closed_components}, {"inconsistent_edges_before", b.inconsistent_edges},
          {"inconsistent_edges", a.inconsistent_edges},
          {"inconsistent_manifold_components_before", b.inconsistent_manifold_components},
          {"inconsistent_manifold_components", a.inconsistent_manifold_components}, {"non_manifold_edges", a.non_manifold_edges},
          {"non_manifold_vertices", a.non_manifold_vertices}, {"boundary_loops", a.boundary_loops},
          {"signed_volume_before", b.signed_volume}, {"signed_volume", a.signed_volume},
          {"front_facing_share_before", optional_number(r.front_share_before)},
          {"front_facing_share", optional_number(r.front_share_after)}, {"patches", r.patches},
          {"patches_flipped_by_view", r.patches_flipped_by_view}, {"patches_undecided", r.patches_undecided},
          {"self_intersections", si ? nlohmann::json(si->pairs) : nlohmann::json(nullptr)},
          {"self_intersections_capped", si ? si->capped : false}};
}

Sample make_sample(size_t index, const InputItem& item, const PrepConfig& c, TokenizerKind kind,
                   const PreparedMesh& prepared, const Mesh& normalized, const Augmentation& a, uint64_t hash,
                   const nlohmann::json& input_facts) {
  Sample s;
  s.variant = a.variant;
  s.key = sample_key(index, item.uid, a.variant);
  const QuantizedMesh stored = tokenizer_input(kind, prepared);
  const TokenizedMesh t = encode_mesh(kind, stored);
  const SequenceStats q = sequence_stats(kind, t, stored);
  s.faces = t.faces;
  std::vector<int16_t> tokens(t.tokens.begin(), t.tokens.end());
  const std::vector<float> points = sample_surface(normalized, c.points, derive_seed(c.seed, item.uid, uint64_t(a.variant), "points"));
  const auto& n = prepared.normalization;
  nlohmann::json j = {
      {"key", s.key},
      {"input_index", index},
      {"variant", a.variant},
      {"tokenizer", std::string(tokenizer_name(kind))},
      {"bins", t.bins},
      {"faces", t.faces},
      {"vertices", t.vertices},
      {"face_count_bucket", face_count_bucket(stored.face_count())},
      {"tokens", tokens.size()},
      {"compression_ratio", q.compression_ratio},
      {"roundtrip_exact", q.roundtrip_exact},
      {"subsequences", t.subsequences},
      {"flipped_faces", t.flipped_faces},
      {"points", c.points},
      {"normalization", {{"center", {n.center[0], n.center[1], n.center[2]}}, {"scale", n.scale}, {"bound", a.bound}}},
      {"augmentation",
       {{"bound", a.bound}, {"azimuth_degrees", a.azimuth_degrees}, {"decimate_target", a.decimate_target},
        {"note", a.decimate_note}}},
      {"content_hash", hex64(hash)},
      {"collapsed_by_quantization", prepared.requantize.degenerate_faces + prepared.requantize.duplicate_faces},
      {"flipped_after_quantization", prepared.flipped_after_quantization},
  };
  j.update(input_facts);  // "surface", and "load_notes" when the loader converted or ignored something
  put_name_field(j, "uid", item.uid);
  put_name_field(j, "source", item.source_path());
  if (!item.metadata.empty()) j["metadata"] = nlohmann::json::parse(item.metadata);
  s.members.emplace_back(s.key + ".tokens.npy", npy_bytes_int16(tokens));
  s.members.emplace_back(s.key + ".points.npy", npy_bytes_float32(points, c.points, 6));
  s.members.emplace_back(s.key + ".json", j.dump() + "\n");
  if (c.write_mesh) s.members.emplace_back(s.key + ".mesh.ply", ply_bytes(stored));
  return s;
}

// `orient` and the self-intersection count; "refused" names a filter the input fails.
nlohmann::json orient_stage(Mesh& welded, const PrepConfig& c) {
  const OrientReport r = orient_mesh(welded, *parse_orient_mode(c.orient));
  const size_t budget = c.max_self_intersections >= 0 ? std::max(c.self_intersection_budget, size_t(c.max_self_intersections) + 1)
                                                      : c.self_intersection_budget;
  std::optional<SelfIntersections> si;
  if (budget > 0) si = count_self_intersections(welded, budget);
  nlohmann::json j = surface_json(r, c.orient, si);
  if (si && c.max_self_intersections >= 0 && si->pairs > size_t(c.max_self_intersections))
    j["refused"] = std::string(si->capped ? "at least " : "") + std::to_string(si->pairs) +
                   " self-intersecting face pairs > max_self_intersections " + std::to_string(c.max_self_intersections);
  return j;
}

}  // namespace

std::string failure_json_line(const Failure& f) {
  nlohmann::json j = {{"input", f.input}, {"stage", f.stage}, {"reason", printable_name(f.reason)}};
  put_name_field(j, "uid", f.uid);
  put_name_field(j, "path", f.path);
  if (f.variant >= 0) j["variant"] = f.variant;
  if (!f.content_hash.empty()) j["content_hash"] = f.content_hash;
  if (!f.duplicate.empty()) j["duplicate"] = f.duplicate;
  if (f.duplicate == "near") j["hausdorff_bins"] = f.hausdorff_bins;
  if (!f.metadata.empty()) j["metadata"] = nlohmann::json::parse(f.metadata);
  return j.dump() + "\n";
}

Failure duplicate_failure(size_t input, const std::string& uid, const std::string& path, const DuplicateIndex::Match& m) {
  return {input, uid, path, "dedupe", duplicate_reason(m), -1, m.kept->content_hash, m.exact ? "exact" : "near",
          m.exact ? 0.0 : m.distance.upper, {}};
}

ProcessedInput failed_input(size_t index, const InputItem& item, const std::string& stage, const std::string& reason) {
  ProcessedInput p;
  p.index = index, p.item = item;
  p.failures.push_back({index, item.uid, item.source_path(), stage, reason, -1, {}, {}, 0, {}});
  return p;
}

ProcessedInput process_input(size_t index, const InputItem& item, const PrepConfig& c, const MeshLoader& loader) {
  ProcessedInput out;
  out.index = index;
  out.item = item;
  auto fail = [&](const std::string& stage, const std::string& reason, int variant = -1) {
    out.failures.push_back({index, item.uid, item.source_path(), stage, reason, variant, {}, {}, 0, {}});
  };
  const TokenizerKind kind = *parse_tokenizer_name(c.tokenizer);
  Mesh welded;
  nlohmann::json measured = nlohmann::json::object();  // what `measure` filter rules read
  try {
    std::error_code ec;
    const auto size = std::filesystem::file_size(item.path, ec);
    if (!ec) measured["file_bytes"] = size;
    if (!ec && size > c.max_file_bytes) {
      fail("load", "file too large (" + std::to_string(size) + " bytes > max_file_bytes " + std::to_string(c.max_file_bytes) + ")");
      return out;
    }
    welded = loader.load(item.path, {.keep_attributes = false, .max_declared_faces = c.max_input_faces});
    if (welded.face_count() > c.max_input_faces) {
      fail("load", "too many faces in the file (" + std::to_string(welded.face_count()) + " > max_input_faces)");
      return out;
    }
    validate_mesh(welded);
    measured["input_faces"] = welded.face_count();
  } catch (const MeshError& e) {
    fail("load", reason_without_path(e.what(), item.path));
    return out;
  } catch (const std::bad_alloc&) {  // in-process loading; a helper reports it as a MeshError
    fail("load", "ran out of memory while loading");
    return out;
  }
  clean_mesh(welded);
  {
    // The original's face-count filter first: it is what variant 0 meets after quantization
    // (orient reverses faces, which changes no face count; variant 0's augmentation is none),
    // and orient and the self-intersection count cost far more than this one quantization on
    // the large meshes the filter refuses.
    Mesh copy = welded;
    normalize_mesh(copy, c.prepare.bound);
    const QuantizedMesh quantized = quantize_mesh(copy, c.prepare.bins);
    if (const std::string problem = face_count_problem(quantized, c); !problem.empty()) {
      fail("filter", problem);
      return out;
    }
    measured["faces"] = quantized.face_count(), measured["vertices"] = quantized.vertex_count();
  }
  nlohmann::json surface;
  try {
    surface = orient_stage(welded, c);
  } catch (const std::exception& e) {  // CGAL's exceptions on a soup it cannot handle
    fail("orient", e.what());
    return out;
  }
  if (surface.contains("refused")) {
    fail("filter", surface["refused"].get<std::string>());
    return out;
  }
  for (const char* m : {"components", "closed_components", "boundary_loops", "non_manifold_edges", "non_manifold_vertices"})
    measured[m] = surface[m];
  if (const std::string why = measure_refusal(c.filters, measured); !why.empty()) {
    fail("filter", why);
    return out;
  }
  nlohmann::json input_facts = {{"surface", surface}};
  if (!welded.notes.empty()) input_facts["load_notes"] = welded.notes;

  for (int variant = 0; variant <= c.augment; ++variant) {
    try {
      Augmentation a = draw_augmentation(c, item.uid, variant, welded.face_count());
      Mesh mesh = welded;
      apply_augmentation(mesh, a);
      PreparedMesh prepared;
      prepared.welded = mesh;
      prepared.normalization = normalize_mesh(mesh, a.bound);
      prepared.quantized = quantize_mesh(mesh, c.prepare.bins, &prepared.requantize);
      if (c.orient == "outward" && quantization_merged(prepared.requantize))
        prepared.flipped_after_quantization = turn_closed_components_outward(prepared.quantized);
      const std::string problem = face_count_problem(prepared.quantized, c);
      if (!problem.empty()) {
        if (variant == 0) {
          fail("filter", problem);
          return out;
        }
        fail("augment", problem, variant);
        continue;
      }
      const uint64_t hash = content_hash(prepared.quantized);
      if (variant == 0) {
        const ShapeSignature shape = shape_signature(prepared.quantized);
        out.content_hash = hash, out.accepted = true, out.shape.assign(shape.begin(), shape.end());
        if (c.dedupe && c.near_duplicates) out.geometry = encode_quantized_mesh(prepared.quantized);
      }
      out.samples.push_back(make_sample(index, item, c, kind, prepared, mesh, a, hash, input_facts));
    } catch (const std::exception& e) {
      if (variant == 0) {
        fail("tokenize", e.what());
        return out;
      }
      fail("augment", e.what(), variant);
    }
  }
  return out;
}

}  // namespace edgebench::prep
