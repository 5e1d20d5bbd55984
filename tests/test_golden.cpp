// The compatibility modes against reference vectors from the public meto and AMT code
// (../shared/golden/README.md): every one of the 508 development meshes must match exactly.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench {
namespace {

std::string golden_path() {
  const char* env = std::getenv("EDGEBENCH_GOLDEN");
  return env ? env : EDGEBENCH_GOLDEN;
}

std::vector<nlohmann::json> read_golden() {
  std::vector<nlohmann::json> lines;
  gzFile f = gzopen(golden_path().c_str(), "rb");
  if (!f) return lines;
  std::string text;
  char buf[1 << 16];
  for (int n; (n = gzread(f, buf, sizeof buf)) > 0;) text.append(buf, size_t(n));
  gzclose(f);
  size_t start = 0;
  for (size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
    if (end > start) lines.push_back(nlohmann::json::parse(text.begin() + long(start), text.begin() + long(end)));
  return lines;
}

const std::vector<nlohmann::json>& golden() {
  static const std::vector<nlohmann::json> lines = read_golden();
  return lines;
}

// First position where the vectors differ, as text for the failure message.
std::string first_difference(const std::vector<int32_t>& got, const std::vector<int32_t>& want) {
  size_t i = 0;
  while (i < got.size() && i < want.size() && got[i] == want[i]) ++i;
  return "lengths " + std::to_string(got.size()) + " vs " + std::to_string(want.size()) + ", first difference at " +
         std::to_string(i);
}

class Golden : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(golden_path()))
      GTEST_SKIP() << "reference vectors not found at " << golden_path() << " (set EDGEBENCH_GOLDEN)";
    ASSERT_EQ(golden().size(), 508u) << "expected 508 reference meshes in " << golden_path();
  }
};

TEST_F(Golden, MetoReproducesEveryReferenceVector) {
  HalfEdgeEncoder encoder(TraversalPolicy::meto());
  size_t matched = 0;
  std::vector<std::string> mismatches;
  Tokens tokens;
  for (const auto& line : golden()) {
    QuantizedMesh m;
    for (const auto& v : line["q"])
      for (int a = 0; a < 3; ++a) m.coords.push_back(v[a].get<uint16_t>());
    for (const auto& f : line["faces"])
      for (int a = 0; a < 3; ++a) m.faces.push_back(f[a].get<uint32_t>());
    encoder.encode(m, tokens);
    std::vector<int32_t> want = line["meto"].get<std::vector<int32_t>>();
    for (auto& t : want) t += token::kMetoRawOffset;
    if (tokens == want) ++matched;
    else if (mismatches.size() < 10) mismatches.push_back(line["name"].get<std::string>() + ": " + first_difference(tokens, want));
  }
  EXPECT_EQ(matched, golden().size()) << ::testing::PrintToString(mismatches);
}

TEST_F(Golden, AmtReproducesEveryReferenceVector) {
  size_t matched = 0;
  std::vector<std::string> mismatches;
  Tokens tokens;
  for (const auto& line : golden()) {
    std::vector<double> positions;
    std::vector<uint32_t> faces;
    for (const auto& v : line["amt_vertices"])
      for (int a = 0; a < 3; ++a) positions.push_back(v[a].get<double>());
    for (const auto& f : line["amt_faces"])
      for (int a = 0; a < 3; ++a) faces.push_back(f[a].get<uint32_t>());
    amt_encode(amt_prepare(positions, faces), tokens);
    const std::vector<int32_t> got = amt_to_raw(tokens), want = line["amt"].get<std::vector<int32_t>>();
    if (got == want) ++matched;
    else if (mismatches.size() < 10) mismatches.push_back(line["name"].get<std::string>() + ": " + first_difference(got, want));
  }
  EXPECT_EQ(matched, golden().size()) << ::testing::PrintToString(mismatches);
}

}  // namespace
}  // namespace edgebench
