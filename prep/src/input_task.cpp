// Prep with isolation: an input's whole processing (process_input) runs in a loader helper, and
// the pipeline thread only sends the task and decodes the reply. Loading alone in the helper
// left the helper idle while the thread processed and the thread idle while the helper loaded;
// on 2 cores the hand-offs left 14% of the CPU time idle (perf sched timehist).
#include "edgebench/load/wire.h"
#include "edgebench/prep/pipeline.h"
#include "prep_internal.h"

namespace edgebench::prep {
namespace {

void put_failure(wire::Writer& w, const Failure& f) {
  w.put(uint64_t(f.input)), w.put(f.uid), w.put(f.path), w.put(f.stage), w.put(f.reason), w.put(int32_t(f.variant));
}

Failure get_failure(wire::Reader& r) {
  Failure f;
  uint64_t input = 0;
  int32_t variant = 0;
  r.get(input), r.get(f.uid), r.get(f.path), r.get(f.stage), r.get(f.reason), r.get(variant);
  f.input = input, f.variant = variant;
  return f;
}

std::string encode_processed_input(const ProcessedInput& p) {
  wire::Writer w;
  w.put(uint8_t(p.accepted)), w.put(p.content_hash), w.put(p.shape), w.put(p.geometry);
  w.put(uint64_t(p.samples.size()));
  for (const Sample& s : p.samples) {
    w.put(int32_t(s.variant)), w.put(s.key), w.put(uint64_t(s.faces)), w.put(uint64_t(s.members.size()));
    for (const auto& [name, bytes] : s.members) w.put(name), w.put(bytes);
  }
  w.put(uint64_t(p.failures.size()));
  for (const Failure& f : p.failures) put_failure(w, f);
  return std::move(w.bytes);
}

ProcessedInput decode_processed_input(const std::string& bytes, size_t index, const InputItem& item) {
  wire::Reader r{bytes};
  ProcessedInput p;
  p.index = index, p.item = item;
  uint8_t accepted = 0;
  r.get(accepted), r.get(p.content_hash), r.get(p.shape), r.get(p.geometry);
  p.accepted = accepted != 0;
  p.samples.resize(r.count());
  for (Sample& s : p.samples) {
    int32_t variant = 0;
    uint64_t faces = 0;
    r.get(variant), r.get(s.key), r.get(faces);
    s.variant = variant, s.faces = faces;
    s.members.resize(r.count());
    for (auto& [name, data] : s.members) r.get(name), r.get(data);
  }
  const uint64_t failures = r.count();
  for (uint64_t i = 0; i < failures; ++i) p.failures.push_back(get_failure(r));
  return p;
}

}  // namespace

ProcessedInput process_input_in_helper(size_t index, const InputItem& item, const std::string& config_json,
                                       const MeshLoader& helpers) {
  wire::Writer task;
  task.put(uint64_t(index)), task.put(item.uid), task.put(item.path), task.put(item.source), task.put(item.metadata);
  task.put(config_json);
  try {
    return decode_processed_input(helpers.run_task(item.path, task.bytes), index, item);
  } catch (const MeshError& e) {  // a crash, a timeout or the memory limit: the input's doing
    return failed_input(index, item, "load", reason_without_path(e.what(), item.path));
  }  // std::runtime_error (a broken helper, a malformed reply) stops the run
}

}  // namespace edgebench::prep

namespace edgebench {

std::string run_prep_input_task(const std::string& task) {
  // The helper serves one run, so the config of the previous task is almost always this one's.
  static std::string last_json;
  static PrepConfig last_config;
  wire::Reader r{task};
  uint64_t index = 0;
  InputItem item;
  std::string config_json;
  r.get(index), r.get(item.uid), r.get(item.path), r.get(item.source), r.get(item.metadata), r.get(config_json);
  if (config_json != last_json) {
    PrepConfig config;
    apply_prep_config_json(config, config_json, "the prep task");
    last_config = config, last_json = config_json;
  }
  return prep::encode_processed_input(prep::process_input(index, item, last_config, MeshLoader()));
}

}  // namespace edgebench
