// The prep config reader and the manifest-independent checks on arbitrary JSON text.
#include <cstdint>
#include <string>

#include "edgebench/core/mesh.h"
#include "edgebench/prep/config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  edgebench::PrepConfig c;
  try {
    edgebench::apply_prep_config_json(c, std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    edgebench::check_prep_config(c);
    edgebench::prep_config_json(c);
  } catch (const edgebench::MeshError&) {
  }
  return 0;
}
