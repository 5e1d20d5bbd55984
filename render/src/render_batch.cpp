// Objects one after another (each a BVH plus textures); the views of an object in parallel,
// and the tiles of a view in parallel inside that.
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "edgebench/batch/failure_reasons.h"
#include "edgebench/batch/inputs.h"
#include "edgebench/batch/output_lock.h"
#include "edgebench/batch/path_text.h"
#include "edgebench/batch/tar_file.h"
#include "edgebench/load/load.h"
#include "edgebench/batch/progress.h"
#include "edgebench/core/random.h"
#include "edgebench/core/text_file.h"
#include "edgebench/render/batch.h"
#include "render_output.h"

namespace edgebench::render {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Cameras given as files: the view index is the file's numeric name (00012.json -> 12),
// otherwise its position in the list.
std::vector<std::pair<int, Camera>> cameras_from_files(const std::vector<std::string>& files, int resolution) {
  std::vector<std::pair<int, Camera>> out;
  std::set<int> seen;
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string stem = fs::path(files[i]).stem().string();
    const bool numeric = !stem.empty() && stem.size() < 9 && std::all_of(stem.begin(), stem.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
    const int index = numeric ? std::stoi(stem) : int(i);
    if (!seen.insert(index).second) throw std::runtime_error(files[i] + ": a second camera for view " + std::to_string(index));
    try {
      Camera c = camera_from_json(read_whole_file(files[i]), resolution);
      if (c.view < 0 && numeric) c.view = index;  // NNNNN.json names the view
      out.emplace_back(index, c);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(files[i] + ": " + e.what());
    }
  }
  return out;
}

}  // namespace

StudioLights studio_lights_from_json(const std::string& text, const StudioLights& base) {
  StudioLights l = base;
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object()) throw std::invalid_argument("lights: not a JSON object");
  auto number = [](const json& v, const std::string& key) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) throw std::invalid_argument("lights: " + key + " is not a finite number");
    return v.get<float>();
  };
  for (const auto& [key, v] : j.items()) {
    if (key == "key_direction" || key == "fill_direction") {
      float* d = key == "key_direction" ? l.key_direction : l.fill_direction;
      if (!v.is_array() || v.size() != 3) throw std::invalid_argument("lights: " + key + " is not three numbers");
      for (int i = 0; i < 3; ++i) d[i] = number(v[size_t(i)], key);
      if (d[0] == 0 && d[1] == 0 && d[2] == 0) throw std::invalid_argument("lights: " + key + " is zero");
    } else if (key == "key_irradiance" || key == "fill_irradiance" || key == "environment") {
      const float x = number(v, key);
      if (x < 0) throw std::invalid_argument("lights: " + key + " is negative");
      (key == "key_irradiance" ? l.key_irradiance : key == "fill_irradiance" ? l.fill_irradiance : l.environment) = x;
    } else if (key == "exposure" || key == "white") {
      const float x = number(v, key);
      if (!(x > 0)) throw std::invalid_argument("lights: " + key + " must be above 0");
      (key == "exposure" ? l.exposure : l.white) = x;
    } else {
      throw std::invalid_argument("lights: unknown field " + key);
    }
  }
  return l;
}

namespace {

json options_json(const RenderBatchOptions& o) {
  json j;
  j["views"] = o.views;
  j["camera_files"] = o.camera_files;
  j["resolution"] = o.layout.resolution;
  j["distance"] = {o.layout.distance_min, o.layout.distance_max};
  j["random_elevation"] = o.layout.random_elevation;
  j["seed"] = o.layout.seed;
  j["spp"] = o.render.spp;
  j["preview"] = o.render.preview;
  j["exr_half"] = o.exr_half;
  j["alpha"] = o.premultiplied_alpha ? "premultiplied" : "straight";
  j["albedo_alpha"] = o.opaque_albedo ? "opaque" : "coverage";
  j["background_normal"] = o.background_normal;
  j["elevation"] = !o.layout.random_elevation ? "fixed" : o.layout.elevation_per_object ? "object" : "view";
  j["layout"] = o.folder_layout;
  j["tar"] = o.tar;
  j["fill"] = o.fill;
  j["visibility"] = o.render.trace_only ? "trace" : "raster";
  j["shading"] = o.render.shading == Shading::studio ? "studio" : "flat";
  if (o.render.shading == Shading::studio) {  // what a Blender scene needs to reproduce the views (bench/blender_views.py)
    const StudioLights& l = o.render.lights;
    j["normals"] = o.render.file_normals ? "file" : "flat";
    j["lights"] = {{"key_direction", l.key_direction},   {"key_irradiance", l.key_irradiance},
                   {"fill_direction", l.fill_direction}, {"fill_irradiance", l.fill_irradiance},
                   {"environment", l.environment},       {"exposure", l.exposure},
                   {"white", l.white}};
    j["lighting_cell"] = o.render.lighting_cell;
  }
  return j;
}

// uid and path by the file-name rule of batch/path_text.h (exact bytes, also when not UTF-8).
void put_input_names(json& j, const InputItem& item) {
  put_name_field(j, "uid", item.uid);
  put_name_field(j, "path", item.source_path());
}

struct ObjectResult {
  json entry;                      // index.json record
  std::string failure_stage, failure_reason;
  ViewImages sheet_tile;
};

int64_t elapsed_ns(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - since).count();
}

// Image buffers handed from view to view (a fresh set is 6 MB to allocate and zero at 512 px).
// A pool, not one set per thread: a thread waiting inside a view's parallel tiles may start
// another view.
class ImagePool {
 public:
  std::unique_ptr<ViewImages> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return std::make_unique<ViewImages>();
    std::unique_ptr<ViewImages> images = std::move(free_.back());
    free_.pop_back();
    return images;
  }
  void give(std::unique_ptr<ViewImages> images) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(images));
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<ViewImages>> free_;
};

// A view is empty when the object covers no pixel of it (alpha 0 everywhere).
bool covers_no_pixel(const ViewImages& v) {
  for (size_t i = 3; i < v.color.size(); i += 4)
    if (v.color[i] > 0) return false;
  return true;
}

// A view is cropped when the object covers a pixel of the image's border.
bool touches_border(const ViewImages& v) {
  auto covered = [&](int x, int y) { return v.color[4 * (size_t(y) * size_t(v.width) + size_t(x)) + 3] > 0; };
  for (int x = 0; x < v.width; ++x)
    if (covered(x, 0) || covered(x, v.height - 1)) return true;
  for (int y = 0; y < v.height; ++y)
    if (covered(0, y) || covered(v.width - 1, y)) return true;
  return false;
}

// Each distinct warning once, in first-seen order, with how often it came when more than once
// (seven materials naming one missing texture are one line).
std::vector<std::string> once_each(const std::vector<std::string>& warnings) {
  std::vector<std::string> out;
  std::vector<size_t> times;
  for (const std::string& w : warnings) {
    const auto at = std::find(out.begin(), out.end(), w);
    if (at != out.end()) {
      ++times[size_t(at - out.begin())];
      continue;
    }
    out.push_back(w), times.push_back(1);
  }
  for (size_t i = 0; i < out.size(); ++i)
    if (times[i] > 1) out[i] += " (" + std::to_string(times[i]) + " times)";
  return out;
}

// The ownership rule of every command that writes a folder: render writes into an empty or new
// folder, or one a render made (its marker, or the index.json of a render before markers);
// anything else is refused, naming what is there, so a prep output or unrelated files are
// never overwritten (render --out on a prep folder replaced its index.json and failures.jsonl).
void claim_render_folder(const fs::path& out) {
  if (fs::exists(out / kRenderMarker)) return;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename() != OutputLock::kFileName) names.push_back(e.path().filename().string());
  bool earlier_render = false;
  if (fs::is_regular_file(out / "index.json")) {
    const json index = json::parse(read_whole_file((out / "index.json").string()), nullptr, false);
    earlier_render = index.is_object() && index.contains("objects") && index.contains("options") && !index.contains("shards");
  }
  if (!names.empty() && !earlier_render) {
    std::sort(names.begin(), names.end());
    std::string listed;
    for (size_t i = 0; i < names.size() && i < 5; ++i) listed += (i ? ", " : "") + printable_name(names[i]);
    if (names.size() > 5) listed += ", ... (" + std::to_string(names.size()) + " entries)";
    const bool prep = fs::exists(out / "run.json") || fs::exists(out / "journal.jsonl");
    throw MeshError(out.string() + ": not empty and not a render output (" + listed + ")" + (prep ? ": it holds a prep run" : "") +
                    "; give render an empty or new folder");
  }
  write_render_marker(out);
}

// Where view `index` of an object goes inside its (partial) folder: the folder itself, or
// G-Objaverse's campos_<res>_v4/NNNNN/.
fs::path view_folder(const fs::path& partial, int index, const RenderBatchOptions& o) {
  if (o.folder_layout != "gobjaverse") return partial;
  return partial / ("campos_" + std::to_string(o.layout.resolution) + "_v4") / view_name(index);
}

// The finished folder as one tar at `tar_path` (written as .tmp and renamed): members
// <root>/<path below the folder>, sorted, reproducible (mode 0644, owner 0, mtime 0). A write
// error is the run's (std::runtime_error), not the input's.
void write_object_tar(const fs::path& folder, const fs::path& tar_path, const std::string& root) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(folder))
    if (e.is_regular_file()) files.push_back(e.path().lexically_relative(folder).generic_string());
  std::sort(files.begin(), files.end());
  try {
    ShardWriter tar(tar_path.string());
    for (const std::string& f : files) tar.add(root + "/" + f, read_whole_file((folder / f).string()));
    tar.finish();
  } catch (const MeshError& e) {
    throw std::runtime_error(e.what());
  }
}

// Renders one object into `folder`.partial and renames it into place.
ObjectResult render_object(const InputItem& item, const fs::path& out, const std::string& object_name,
                           const std::vector<std::pair<int, Camera>>& fixed, const RenderBatchOptions& o, const MeshLoader& loader,
                           RenderTimes& times) {
  const fs::path folder = out / object_name;
  ObjectResult r;
  std::string stage = "load";
  try {
    const auto start = std::chrono::steady_clock::now();
    Mesh mesh = to_render_frame(loader.load(item.path));
    if (mesh.face_count() > o.max_faces)
      throw MeshError("too many faces to render (" + std::to_string(mesh.face_count()) + " > " + std::to_string(o.max_faces) + ", --max-faces)");
    double radius = 0;  // of the sphere about the box centre (the origin: to_render_frame centres the box)
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
      const float* p = &mesh.positions[3 * v];
      radius = std::max(radius, std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]));
    }
    stage = "scene";
    std::vector<std::string> warnings;
    const ObjectScene scene(std::move(mesh), &warnings);
    std::vector<std::pair<int, Camera>> cameras = fixed;
    ViewLayoutOptions layout = o.layout;
    if (o.fill > 0) {
      // A mesh whose vertices are all one point has no size to frame (its views would be empty).
      if (!(radius > 0)) throw MeshError("nothing to frame with --fill: every vertex lies at one point");
      layout.distance_min = layout.distance_max = distance_to_fill(radius, o.fill, layout.resolution);
    }
    if (cameras.empty())
      for (const Camera& c : make_view_cameras(o.views, item.uid, layout)) cameras.emplace_back(c.view, c);
    stage = "write";
    const fs::path partial = folder.string() + ".partial";
    fs::remove_all(partial);
    fs::create_directories(partial);
    std::atomic<int> cropped{0}, empty{0};
    std::vector<uint8_t> view_empty(cameras.size(), 0);
    std::atomic<bool> out_of_time{false};
    static ImagePool pool;
    ViewFileOptions files;
    files.preview = o.render.preview, files.exr_half = o.exr_half;
    files.premultiplied_alpha = o.premultiplied_alpha, files.opaque_albedo = o.opaque_albedo;
    std::copy(o.background_normal, o.background_normal + 3, files.background_normal);
    tbb::parallel_for(size_t(0), cameras.size(), [&](size_t i) {
      if (out_of_time || double(elapsed_ns(start)) * 1e-9 > o.object_time_budget_s) return void(out_of_time = true);
      std::unique_ptr<ViewImages> images = pool.take();
      scene.render(cameras[i].second, o.render, &times, *images);
      cropped += touches_border(*images) ? 1 : 0;
      view_empty[i] = covers_no_pixel(*images) ? 1 : 0;
      empty += view_empty[i];
      const auto t0 = std::chrono::steady_clock::now();
      const fs::path views = view_folder(partial, cameras[i].first, o);
      if (views != partial) fs::create_directories(views);
      write_view(views.string(), cameras[i].first, cameras[i].second, *images, scene, files);
      times.encode_ns += elapsed_ns(t0);
      pool.give(std::move(images));
    });
    if (out_of_time) {
      stage = "render";
      char text[160];
      std::snprintf(text, sizeof text, "rendering took longer than the time budget of %g s per object (--object-timeout)", o.object_time_budget_s);
      throw MeshError(text);
    }
    fs::remove_all(folder);
    if (o.tar) {
      write_object_tar(partial, folder.string() + ".tar", folder.filename().string());
      fs::remove_all(partial);
    } else {
      fs::rename(partial, folder);
    }
    json views = json::array();
    for (const auto& [index, camera] : cameras) views.push_back(index);
    r.entry = {{"folder", object_name}, {"views", views}, {"cropped_views", cropped.load()}};
    if (o.tar) r.entry["tar"] = object_name + ".tar";
    json empty_views = json::array();  // the object covers no pixel of these (seen edge-on, or too small)
    for (size_t i = 0; i < cameras.size(); ++i)
      if (view_empty[i]) empty_views.push_back(cameras[i].first);
    r.entry["empty_views"] = empty_views;
    if (!cameras.empty() && fixed.empty()) r.entry["distance"] = cameras.front().second.distance;
    put_input_names(r.entry, item);
    if (cropped > 0) {
      char text[160];
      std::snprintf(text, sizeof text, "%d of %zu views cropped (the object touches the image border; the default distance %g never crops)",
                    cropped.load(), cameras.size(), kDefaultDistance);
      warnings.push_back(text);
    }
    if (empty > 0)
      warnings.push_back(std::to_string(empty.load()) + " of " + std::to_string(cameras.size()) +
                         " views are empty (the object covers no pixel: seen edge-on, or too small or degenerate to cover one)");
    warnings = once_each(warnings);
    for (std::string& w : warnings) {
      w = printable_name(w);
      std::fprintf(stderr, "render: warning: %s: %s\n", printable_name(item.source_path()).c_str(), w.c_str());
    }
    r.entry["warnings"] = warnings;
    if (!o.contact_sheet.empty()) {
      Camera c = cameras.front().second;
      const double s = double(o.sheet_resolution) / c.width;
      c.width = c.height = o.sheet_resolution, c.fx *= s, c.fy *= s, c.cx *= s, c.cy *= s;
      RenderOptions sheet = o.render;
      sheet.preview = true;
      r.sheet_tile = scene.render(c, sheet);
    }
  } catch (const MeshError& e) {  // the input's fault: logged, the batch goes on
    std::error_code ec;
    fs::remove_all(folder.string() + ".partial", ec);
    r.failure_stage = stage;
    r.failure_reason = reason_without_path(e.what(), item.path);
  } catch (const std::bad_alloc&) {
    r.failure_stage = stage;
    r.failure_reason = "ran out of memory";
  } catch (...) {  // the run's fault (a write error, a broken loader helper): it stops, as prep does
    std::error_code ec;
    fs::remove_all(folder.string() + ".partial", ec);
    throw;
  }
  std::error_code ec;
  if (!r.failure_stage.empty()) fs::remove_all(folder.string() + ".partial", ec);
  return r;
}

}  // namespace

std::string gobjaverse_object_path(const std::string& uid) {
  std::vector<std::string> parts;
  for (size_t start = 0;;) {
    const size_t slash = uid.find('/', start);
    parts.push_back(uid.substr(start, slash == std::string::npos ? std::string::npos : slash - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  if (is_supported_mesh_file(parts.back())) parts.back() = fs::path(parts.back()).stem().string();
  const auto safe = [](const std::string& p) {
    return !p.empty() && p.size() <= 100 &&
           std::all_of(p.begin(), p.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; });
  };
  if (parts.size() <= 2 && std::all_of(parts.begin(), parts.end(), safe)) return parts.size() == 1 ? parts[0] : parts[0] + "/" + parts[1];
  return object_folder_name(uid);
}

std::string object_folder_name(const std::string& uid) {
  std::string name;
  for (char c : uid) name += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ? c : '_';
  if (!name.empty() && name == uid && name[0] != '.' && name.size() <= 200 && name.find(".partial") == std::string::npos) return name;
  char hash[24];
  std::snprintf(hash, sizeof hash, "_%08llx", static_cast<unsigned long long>(fnv1a(uid) & 0xFFFFFFFFull));
  for (char& c : name) c = c == '.' ? '_' : c;  // no leading dot, no ".partial"
  return name.substr(0, 180) + hash;
}

RenderBatchSummary render_batch(const RenderBatchOptions& options) {
  RenderBatchOptions o = options;
  if (o.views.empty() && o.camera_files.empty()) o.views = parse_views("all");
  if (o.render.spp < 1 || o.render.spp > 1024) throw std::runtime_error("--spp must be 1..1024");
  // The studio lattice's spacing is given for 512 px: as coarse in pixels at any resolution.
  if (o.layout.resolution > 0) o.render.lighting_cell = options.render.lighting_cell * 512.0 / o.layout.resolution;
  if (o.sheet_resolution < 8 || o.sheet_resolution > 4096) throw std::runtime_error("--sheet-res must be 8..4096");
  if (o.folder_layout != "edgebench" && o.folder_layout != "gobjaverse")
    throw std::runtime_error("--layout must be edgebench or gobjaverse, not '" + o.folder_layout + "'");
  const auto start = std::chrono::steady_clock::now();
  const MeshLoader loader(o.isolation);
  loader.start_helpers(1);  // objects load one after another; its start-up overlaps ours
  ListOptions listing;
  listing.follow_symlinks = o.follow_symlinks;
  listing.quiet = o.quiet;
  const InputList list = list_input_table(o.input, listing);  // holds an archive's extracted files
  const std::vector<InputItem>& inputs = list.items;
  const auto [begin, end] = part_range(inputs.size(), o.part);
  const auto fixed = cameras_from_files(o.camera_files, o.layout.resolution);
  make_view_cameras(o.views, "", o.layout);  // checks the layout options before any work
  const fs::path out(o.out);
  const OutputLock lock(o.out, "render");  // creates the folder; a second render into it is refused
  claim_render_folder(out);

  const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  RenderBatchSummary summary;
  summary.inputs = end - begin;
  RenderTimes times;
  json objects = json::array();
  std::string failures;
  std::set<std::string> folders;
  std::vector<ViewImages> sheet;
  std::vector<std::string> sheet_labels;  // the object folders: what a reader looks for in OUT
  Progress progress("render", "objects", end - begin, 0, o.quiet);
  for (size_t i = begin; i < end; ++i) {
    const InputItem& item = inputs[i];
    const std::string name = o.folder_layout == "gobjaverse" ? gobjaverse_object_path(item.uid) : object_folder_name(item.uid);
    ObjectResult r;
    if (!item.refusal.empty()) {
      r.failure_stage = "load", r.failure_reason = item.refusal;
    } else if (!folders.insert(name).second) {
      r.failure_stage = "input", r.failure_reason = "duplicate uid '" + printable_name(item.uid) + "' (its folder is taken)";
    } else if (o.resume && (o.tar ? fs::is_regular_file(out / (name + ".tar")) : fs::is_directory(out / name)) &&
               o.contact_sheet.empty()) {
      ++summary.skipped;
      r.entry = {{"folder", name}, {"resumed", true}};
      if (o.tar) r.entry["tar"] = name + ".tar";
      put_input_names(r.entry, item);
    } else {
      r = render_object(item, out, name, fixed, o, loader, times);
    }
    if (!r.failure_stage.empty()) {
      json line = {{"input", i}, {"stage", r.failure_stage}, {"reason", printable_name(r.failure_reason)}};
      put_input_names(line, item);
      failures += line.dump() + "\n";
      std::fprintf(stderr, "render: skipped %s: %s\n", printable_name(item.source_path()).c_str(), printable_name(r.failure_reason).c_str());
      ++summary.failures;
    } else {
      r.entry["input"] = i;
      summary.views += r.entry.contains("views") ? r.entry["views"].size() : 0;
      objects.push_back(r.entry);
      if (!r.sheet_tile.color.empty()) sheet.push_back(std::move(r.sheet_tile)), sheet_labels.push_back(name);
    }
    progress.update(i + 1 - begin, summary.failures);
  }
  progress.finish(end - begin, summary.failures);
  summary.objects = objects.size();
  json index = {{"options", options_json(o)}, {"objects", objects}};
  if (o.part.count > 1)  // a merge of all parts writes the index of one run, without this
    index["part"] = {{"index", o.part.index}, {"count", o.part.count}, {"begin", begin}, {"end", end}, {"inputs_total", inputs.size()}};
  write_file_atomically((out / "index.json").string(), index.dump(2) + "\n");
  write_file_atomically((out / "failures.jsonl").string(), failures);
  summary.failure_reasons = count_failure_reasons(failures);
  if (!sheet.empty()) {
    std::vector<const ViewImages*> tiles;
    for (const ViewImages& v : sheet) tiles.push_back(&v);
    int w = 0, h = 0;
    const auto pixels = contact_sheet(tiles, sheet_labels, int(std::ceil(std::sqrt(double(tiles.size())))), &w, &h);
    write_png(o.contact_sheet, w, h, pixels);
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.visibility_s = times.visibility_ns * 1e-9, summary.shade_s = times.shade_ns * 1e-9, summary.encode_s = times.encode_ns * 1e-9;
  summary.samples = times.samples;
  return summary;
}

}  // namespace edgebench::render
