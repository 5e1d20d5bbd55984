// The prep config reader and the manifest-independent checks on arbitrary text, read as JSON
// and as TOML (toml++ itself is not instrumented: this checks what our side makes of its output).
#include <cstdint>
#include <string>

#include "edgebench/core/mesh.h"
#include "edgebench/prep/config.h"

namespace {
void apply_and_check(const std::string& json) {
  edgebench::PrepConfig c;
  try {
    edgebench::apply_prep_config_json(c, json, "fuzz.json");
    edgebench::check_prep_config(c);
    edgebench::prep_config_json(c);
  } catch (const edgebench::MeshError&) {
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  apply_and_check(text);
  try {
    apply_and_check(edgebench::prep_config_toml_as_json(text, "fuzz.toml"));
  } catch (const edgebench::MeshError&) {
  }
  return 0;
}
