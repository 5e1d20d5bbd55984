// edgebench render (the edgebench-render binary) --input MESH|DIR|MANIFEST --out OUT [--views all|front|LIST] [--res 512]
//                  [--spp N] [--distance D | --distance-range A,B] [--random-elevation] [--seed S]
//                  [--cameras FILE...] [--threads N] [--preview] [--exr-half] [--contact-sheet PNG] [--resume]
//                  [--shading flat|studio] [--normals file|flat] [--layout edgebench|gobjaverse] [--tar] ...
#include <cstdio>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>

#include "commands.h"
#include "edgebench/render/batch.h"

namespace edgebench::cli {

void add_render(CLI::App& app) {
  struct Args {
    render::RenderBatchOptions options;
    std::string views = "all";
    std::optional<double> distance;
    std::vector<double> distance_range;
    std::string visibility = "raster", shading = "flat", normals = "file", lights, style = "edgebench", alpha = "straight";
    std::string albedo_alpha = "coverage", elevation = "fixed";
    std::vector<float> background_normal;
    uint64_t seed = 0;
    bool in_process = false;
    std::optional<double> max_failure_rate;
    std::optional<size_t> part_index, part_count;
    std::vector<std::string> merge;
    std::string export_from, background = "white";
  };
  auto a = std::make_shared<Args>();
  auto* cmd = &app;
  auto* input = cmd->add_option("--input", a->options.input, "mesh file, folder (searched recursively), manifest or archive");
  auto* merge = cmd->add_option("--merge", a->merge, "PART... : merge the outputs of a split render (given in part order) into --out, as one run")
                    ->excludes(input);
  cmd->add_option("--export-images", a->export_from,
                  "RENDER_OUT: its colour views over --background as one flat folder --out/<object>_NNNNN.png (for FID / KID "
                  "with torch-fidelity or clean-fid)")
      ->excludes(input)->excludes(merge);
  cmd->add_option("--background", a->background, "white or black: what --export-images composites the views over")
      ->check(CLI::IsMember({"white", "black"}))->capture_default_str();
  cmd->add_option("--shard-index", a->part_index, "this part of a split run (also SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX)");
  cmd->add_option("--num-shards", a->part_count, "number of parts (also EDGEBENCH_NUM_PARTS)");
  cmd->add_option("--out", a->options.out, "output folder: OUT/<object>/NNNNN{.png,_albedo.png,_nd.exr,.json}")->required();
  cmd->add_option("--layout", a->options.folder_layout,
                  "edgebench (OUT/<object>/NNNNN.png, default) or gobjaverse (OUT/<object>/campos_512_v4/NNNNN/NNNNN.png, "
                  "as G-Objaverse loaders read it; a uid GROUP/INDEX is kept)")
      ->check(CLI::IsMember({"edgebench", "gobjaverse"}));
  cmd->add_option("--visibility", a->visibility,
                  "raster (default: faces rasterized where every vertex is in front of the camera, Embree rays elsewhere) or "
                  "trace (every sample an Embree ray)")
      ->check(CLI::IsMember({"raster", "trace"}));
  cmd->add_option("--shading", a->shading,
                  "flat (default: per face, camera-fixed lamps) or studio (smooth normals, metallic-roughness, world-fixed "
                  "suns with shadows, an occluded sky, a tone curve; docs/RENDER.md)")
      ->check(CLI::IsMember({"flat", "studio"}));
  cmd->add_option("--normals", a->normals, "studio: file (the file's vertex normals where it has them, default) or flat (each face's own)")
      ->check(CLI::IsMember({"file", "flat"}));
  cmd->add_option("--lights", a->lights,
                  "studio: a JSON file of light fields to change (key_direction, key_irradiance, fill_direction, fill_irradiance, "
                  "environment, exposure, white; index.json's options.lights is one)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--style", a->style,
                  "edgebench (default) or gobjaverse: every G-Objaverse convention at once (--layout gobjaverse --shading studio "
                  "--fill 0.8 --elevation object --exr-half --alpha premultiplied --albedo-alpha opaque --background-normal 0,0,1; "
                  "an option given as well wins; docs/RENDER.md, \"Conventions\")")
      ->check(CLI::IsMember({"edgebench", "gobjaverse"}));
  cmd->add_option("--alpha", a->alpha, "NNNNN.png's alpha: straight (default) or premultiplied (RGB x alpha)")
      ->check(CLI::IsMember({"straight", "premultiplied"}));
  cmd->add_option("--albedo-alpha", a->albedo_alpha, "NNNNN_albedo.png: coverage (default: alpha as the colour's) or opaque (over black, alpha 255)")
      ->check(CLI::IsMember({"coverage", "opaque"}));
  cmd->add_option("--background-normal", a->background_normal, "X,Y,Z: NNNNN_nd.exr's RGB where nothing is hit (default 0,0,0)")
      ->delimiter(',')->expected(3);
  cmd->add_option("--elevation", a->elevation,
                  "fixed (default: ring A 20, ring B 0 degrees), view (one draw per view in SPEC 6's ranges, as --random-elevation) "
                  "or object (one draw per object and ring)")
      ->check(CLI::IsMember({"fixed", "view", "object"}));
  cmd->add_flag("--tar", a->options.tar, "one tar per object (OUT/<object>.tar holding <object's last part>/...) instead of a folder");
  cmd->add_option("--views", a->views, "all (40), front (12-23, 33-39) or a list such as 0,5,12-23");
  cmd->add_option("--res", a->options.layout.resolution, "image width and height in pixels (default 512)");
  cmd->add_option("--spp", a->options.render.spp, "jittered samples per pixel for colour and alpha (default 4)");
  auto* d = cmd->add_option("--distance", a->distance, "camera distance from the object's centre (default 2.6: no view of the normalized object, 1 across, is cropped)");
  auto* range = cmd->add_option("--distance-range", a->distance_range, "A,B: one distance per object drawn from the seed")
                    ->delimiter(',')->expected(2)->excludes(d);
  cmd->add_option("--fill", a->options.fill,
                  "F in (0, 1]: each object's distance set so its bounding sphere spans F of the frame (never cropped); "
                  "G-Objaverse-like framing is about 0.8")
      ->check(CLI::Range(1e-6, 1.0))->excludes(d)->excludes(range);
  cmd->add_flag("--random-elevation", a->options.layout.random_elevation, "draw elevations in SPEC 6's ranges (default: ring A 20, ring B 0 degrees)");
  cmd->add_option("--seed", a->seed, "seed of distances, elevations and jitter (default 0)");
  cmd->add_option("--cameras", a->options.camera_files, "render exactly these camera JSON files (NNNNN.json names the view)");
  cmd->add_option("--threads", a->options.threads, "threads (0 = all cores); images do not depend on it");
  cmd->add_flag("--preview", a->options.render.preview, "wireframe with back faces tinted: NNNNN_preview.png only");
  cmd->add_flag("--exr-half", a->options.exr_half, "store NNNNN_nd.exr as float16 (as G-Objaverse's files are commonly read; depth to ~1e-3 relative)");
  cmd->add_option("--contact-sheet", a->options.contact_sheet, "also write one PNG with a preview tile per object");
  cmd->add_option("--sheet-res", a->options.sheet_resolution, "tile size of the contact sheet (default 256)");
  cmd->add_flag("--resume", a->options.resume, "keep objects whose folder is complete");
  cmd->add_option("--load-timeout", a->options.isolation.time_budget_s, "seconds one file may take to load before it is skipped (default 60)");
  cmd->add_option("--max-faces", a->options.max_faces, "objects with more faces (after loading) are failure lines, not rendered")
      ->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--object-timeout", a->options.object_time_budget_s,
                  "seconds one object's views may take; views not begun by then are not rendered and the object is a failure line")
      ->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_flag("--no-isolation", a->in_process, "load in this process (a crashing importer then ends the run)");
  cmd->add_flag("--quiet", a->options.quiet, "no progress output");
  cmd->add_flag("--follow-symlinks", a->options.follow_symlinks, "read symlinks in the input folder that lead out of it (refused by default)");
  add_max_failure_rate_option(cmd, a->max_failure_rate);
  cmd->callback([a, cmd] {
    render::RenderBatchOptions o = a->options;
    if (!a->export_from.empty()) {
      const uint8_t level = a->background == "white" ? 255 : 0;
      const uint8_t background[3] = {level, level, level};
      const render::ImageExportSummary s = render::export_view_images(a->export_from, o.out, background);
      for (const auto& f : s.failures) std::fprintf(stderr, "edgebench render: %s\n", f.c_str());
      std::printf("render --export-images: %zu objects, %zu images over %s in %s, %zu failures\n", s.objects, s.images,
                  a->background.c_str(), o.out.c_str(), s.failures.size());
      if (!s.failures.empty()) throw CLI::RuntimeError(1);
      return;
    }
    if (!a->merge.empty()) {
      const render::RenderBatchSummary s = render::merge_render_outputs(a->merge, o.out);
      std::printf("render --merge: %zu parts -> %zu inputs, %zu objects (%zu views), %zu failures (%s/failures.jsonl)\n", a->merge.size(),
                  s.inputs, s.objects, s.views, s.failures, o.out.c_str());
      return;
    }
    if (o.input.empty()) throw CLI::RequiredError("--input");
    try {
      o.part = resolve_part(a->part_index, a->part_count);
    } catch (const MeshError& e) {  // a usage error: exit 2
      throw CLI::ValidationError(e.what());
    }
    try {
      if (o.camera_files.empty()) o.views = render::parse_views(a->views);
    } catch (const std::invalid_argument& e) {  // a usage error: exit 2
      throw CLI::ValidationError(std::string("--") + e.what());
    }
    // --style gobjaverse: its values for every convention not given on the command line.
    const bool gobjaverse = a->style == "gobjaverse";
    auto given = [&](const char* name) { return cmd->count(name) > 0; };
    if (gobjaverse) {
      if (!given("--layout")) o.folder_layout = "gobjaverse";
      if (!given("--shading")) a->shading = "studio";
      if (!given("--fill") && !given("--distance") && !given("--distance-range")) o.fill = 0.8;
      if (!given("--elevation") && !given("--random-elevation")) a->elevation = "object";
      if (!given("--exr-half")) o.exr_half = true;
      if (!given("--alpha")) a->alpha = "premultiplied";
      if (!given("--albedo-alpha")) a->albedo_alpha = "opaque";
      if (!given("--background-normal")) a->background_normal = {0, 0, 1};
    }
    if (o.layout.random_elevation && given("--elevation") && a->elevation != "view")
      throw CLI::ValidationError("--random-elevation is --elevation view; give one of them");
    if (a->elevation != "fixed") o.layout.random_elevation = true;
    o.layout.elevation_per_object = a->elevation == "object";
    o.premultiplied_alpha = a->alpha == "premultiplied";
    o.opaque_albedo = a->albedo_alpha == "opaque";
    if (!a->background_normal.empty()) std::copy(a->background_normal.begin(), a->background_normal.end(), o.background_normal);
    o.render.shading = a->shading == "studio" ? render::Shading::studio : render::Shading::flat;
    if (a->distance) o.layout.distance_min = o.layout.distance_max = *a->distance;
    if (!a->distance_range.empty()) o.layout.distance_min = a->distance_range[0], o.layout.distance_max = a->distance_range[1];
    o.layout.seed = o.render.seed = a->seed;
    o.render.trace_only = a->visibility == "trace";
    o.render.file_normals = a->normals == "file";
    if (!a->lights.empty()) {
      std::ifstream in(a->lights);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      try {
        o.render.lights = render::studio_lights_from_json(text);
      } catch (const std::invalid_argument& e) {  // a usage error: exit 2
        throw CLI::ValidationError(a->lights + ": " + e.what());
      }
    }
    if (!a->in_process) o.isolation.worker_command = load_worker_command();
    const render::RenderBatchSummary s = render::render_batch(o);
    std::printf("render: %zu inputs -> %zu objects (%zu views), %zu kept from an earlier run, %zu failures (%s/failures.jsonl), %.2f s\n",
                s.inputs, s.objects - s.skipped, s.views, s.skipped, s.failures, o.out.c_str(), s.seconds);
    std::printf("render: time summed over threads: visibility %.2f s (%.1f M samples), shade %.2f s, encode %.2f s\n", s.visibility_s, s.samples * 1e-6,
                s.shade_s, s.encode_s);
    print_failure_reasons(s.failure_reasons);
    exit_on_failure_rate(s.failures, s.inputs, a->max_failure_rate);
  });
}

}  // namespace edgebench::cli
