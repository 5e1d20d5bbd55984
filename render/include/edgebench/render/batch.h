// `edgebench render`: views of every input (a mesh, a folder, a manifest or an archive) written
// as OUT/<object>/NNNNN{.png,_albedo.png,_nd.exr,.json}, or in G-Objaverse's layout
// OUT/<object>/campos_512_v4/NNNNN/NNNNN{...} (`layout = "gobjaverse"`), either as folders or
// as one tar per object (OUT/<object>.tar holding <last part of object>/...), plus
// OUT/index.json (objects, their views and warnings, the effective options) and
// OUT/failures.jsonl. docs/RENDER.md, "Layouts".
#pragma once
#include <string>
#include <vector>

#include "edgebench/batch/parts.h"
#include "edgebench/load/load_isolated.h"
#include "edgebench/render/camera.h"
#include "edgebench/render/render.h"

namespace edgebench::render {

struct RenderBatchOptions {
  std::string input, out;
  std::vector<int> views;                 // empty: all 40
  std::vector<std::string> camera_files;  // instead of views: exactly these cameras
  ViewLayoutOptions layout;
  RenderOptions render;
  int threads = 0;                        // 0: all cores
  bool resume = false;                    // keep objects whose folder is complete
  bool follow_symlinks = false;           // read symlinks in the input folder that lead out of it
  bool quiet = false;
  bool exr_half = false;                  // NNNNN_nd.exr as float16 (half the bytes; depth to ~1e-3 relative)
  bool premultiplied_alpha = false;       // NNNNN.png: RGB x alpha (else straight alpha)
  bool opaque_albedo = false;             // NNNNN_albedo.png over black, alpha 255 (else alpha = coverage)
  float background_normal[3] = {0, 0, 0};  // NNNNN_nd.exr's RGB where nothing is hit
  std::string folder_layout = "edgebench";  // or "gobjaverse": <object>/campos_<res>_v4/NNNNN/NNNNN...
  bool tar = false;                       // one tar per object (OUT/<object>.tar) instead of a folder
  // > 0: each object's distance is set so that its bounding sphere (about the centre of its
  // box, through its farthest vertex) spans this share of the frame's width; no view is cropped.
  double fill = 0;
  Part part;                              // this part of a split run: inputs part_range(n, part) (batch/parts.h)
  std::string contact_sheet;              // PNG path: one preview tile per object
  int sheet_resolution = 256;
  IsolationOptions isolation;             // loading in helper processes (the CLI turns it on)
  // Budgets per object (a small file can stand for millions of faces): more faces is a failure
  // line before any view, and views not begun when the time is up are not rendered (the
  // object is a failure line; its folder is not written).
  size_t max_faces = 2'000'000;
  double object_time_budget_s = 600;
};

struct RenderBatchSummary {
  size_t inputs = 0, objects = 0, skipped = 0, views = 0, failures = 0;  // failures: failed inputs
  std::vector<std::pair<std::string, size_t>> failure_reasons;  // "stage: reason" (numbers as N), most first
  double seconds = 0;
  double visibility_s = 0, shade_s = 0, encode_s = 0;  // summed over threads
  int64_t samples = 0;                                 // samples resolved (traced or rasterized)
};

// Each object is rendered into OUT/<folder>.partial and renamed when complete, so a folder
// under its final name always holds every view. A bad input is logged and skipped.
// Throws std::runtime_error for a bad input list, options, an unusable output folder, a write
// error (disk full) or a loader helper that cannot run; the objects finished before stay.
RenderBatchSummary render_batch(const RenderBatchOptions& options);

// A light rig from JSON text: an object with any of StudioLights' fields (key_direction,
// key_irradiance, fill_direction, fill_irradiance, environment, exposure, white), the rest as
// `base` has them (index.json's options.lights is such an object). Throws std::invalid_argument
// naming the field for an unknown key, a wrong type, a zero direction, a negative light or a
// non-positive exposure or white point.
StudioLights studio_lights_from_json(const std::string& text, const StudioLights& base = {});

// `edgebench render --merge`: the part outputs of a split render (given in part order) as the
// output of one run: objects and their files (hard links, else copies; the parts stay as they
// were), failures in input order, one index.json. An object whose folder an earlier part already
// holds (a uid listed in two parts) becomes the "duplicate uid" failure one run writes. The
// merge is built beside OUT and renamed into place; OUT must be new or empty. Throws
// std::runtime_error naming the part for a missing or unfinished part, parts of other runs or
// options, or parts out of order.
RenderBatchSummary merge_render_outputs(const std::vector<std::string>& parts, const std::string& out);

// OUT/<folder> of a uid: the uid where it is a safe file name ([A-Za-z0-9._-], not starting
// with '.'), otherwise a cleaned form (dots too) plus 8 hex digits of its hash.
std::string object_folder_name(const std::string& uid);

// The object's path below OUT in the gobjaverse layout: G-Objaverse names objects GROUP/INDEX
// ("0/10005", read by loaders as <gobj_uid>.tar holding INDEX/campos_512_v4/...), so a uid of
// one or two parts of [A-Za-z0-9_-] (a mesh file extension of the last part dropped:
// "0/10005.glb" -> "0/10005") is kept as it is; any other uid becomes object_folder_name(uid).
std::string gobjaverse_object_path(const std::string& uid);

// `edgebench render --export-images RENDER_OUT --out DIR`: every colour view of a finished
// render (index.json's objects; edgebench or gobjaverse layout) composited over `background`
// (straight alpha, sRGB values) into DIR/<object>_NNNNN.png, one flat folder of opaque images:
// what torch-fidelity (`fidelity --input1 DIR`) and clean-fid (`fid.compute_fid(DIR, ...)`) read
// for FID / KID with their own feature extractors. A gobjaverse GROUP/INDEX object is
// GROUP+INDEX. DIR must be new or empty. An unreadable PNG is a failure line, the rest go on.
// Throws std::runtime_error for a folder that is no finished render, a --tar or --preview render.
struct ImageExportSummary {
  size_t objects = 0, images = 0;
  std::vector<std::string> failures;  // "<file>: <reason>"
};
ImageExportSummary export_view_images(const std::string& render_out, const std::string& out, const uint8_t background[3]);

}  // namespace edgebench::render
