// prep at Objaverse scale: metadata from manifests and adapters into every sample, filters on
// it, the status table, and archives as inputs. The fixtures are built here from corpus meshes
// (converted to GLB by assimp's exporter): a folder laid out as the `objaverse` package
// downloads it, Cap3D's caption CSV, and a TRELLIS-style metadata.csv.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <set>

#include "cli_runner.h"
#include "edgebench/batch/csv.h"
#include "edgebench/load/load.h"
#include "edgebench/prep/config.h"
#include "edgebench/prep/filters.h"
#include "edgebench/batch/tar_file.h"

namespace edgebench {
namespace {
namespace fs = std::filesystem;
using testing::read_file;
using testing::run_cli;
using testing::scratch;

const std::string kCorpus = EDGEBENCH_CORPUS;

struct MockObject {
  std::string uid, group, name, license, caption;  // empty license / caption: the field is absent
  std::vector<std::string> tags;
};

std::string shell_quote(const std::string& s) { return "'" + s + "'"; }

void run_shell(const std::string& command) { ASSERT_EQ(std::system(command.c_str()), 0) << command; }

void write_gzip(const fs::path& path, const std::string& text) {
  std::ofstream(path.string().substr(0, path.string().size() - 3), std::ios::binary) << text;
  run_shell("gzip -nf " + shell_quote(path.string().substr(0, path.string().size() - 3)));
}

// hf-objaverse-v1/ with glbs/000-000 and glbs/000-001, metadata/*.json.gz, object-paths.json.gz
// (which also lists objects that were not downloaded), and Cap3D's captions.csv beside it.
struct MockObjaverse {
  fs::path root, captions;
  std::vector<MockObject> objects;
};

const MockObjaverse& mock_objaverse() {
  static const MockObjaverse mock = [] {
    MockObjaverse m;
    const fs::path base = testing::process_scratch("mock_objaverse");
    m.root = base / "hf-objaverse-v1";
    std::vector<std::string> meshes;
    for (const auto& e : fs::recursive_directory_iterator(kCorpus))
      if (e.is_regular_file() && e.path().extension() == ".obj" && e.file_size() < 60'000) meshes.push_back(e.path().string());
    std::sort(meshes.begin(), meshes.end());
    meshes.resize(std::min<size_t>(meshes.size(), 24));
    std::mt19937_64 rng(7);
    const char* licenses[] = {"by", "by-sa", "by-nc", "cc0", ""};
    const char* captions[] = {"a wooden chair", "a living room scene, with a sofa", "Lamp, \"brass\"", "",
                              "a small ROOM with a bed", "a red car", "scenery of hills"};
    nlohmann::json paths = nlohmann::json::object();
    std::map<std::string, nlohmann::json> metadata;
    for (size_t i = 0; i < meshes.size() + 5; ++i) {
      MockObject o;
      char uid[33];
      std::snprintf(uid, sizeof uid, "%016llx%016llx", (unsigned long long)rng(), (unsigned long long)rng());
      o.uid = uid;
      o.group = i % 2 ? "000-001" : "000-000";
      paths[o.uid] = "glbs/" + o.group + "/" + o.uid + ".glb";
      if (i >= meshes.size()) continue;  // listed, not downloaded
      o.name = (i % 5 == 3 ? "test " : i % 5 == 4 ? "Test " : "object ") + std::to_string(i);
      o.license = licenses[i % 5];
      o.caption = captions[i % 7];
      o.tags = {"tag" + std::to_string(i % 3), "game"};
      const fs::path glb = m.root / "glbs" / o.group / (o.uid + ".glb");
      fs::create_directories(glb.parent_path());
      run_shell("assimp export " + shell_quote(meshes[i]) + " " + shell_quote(glb.string()) + " -fglb2 >/dev/null 2>&1");
      nlohmann::json a = {{"uid", o.uid}, {"name", o.name}, {"description", "made by hand"},
                          {"thumbnails", {{"images", {{{"url", "https://example.invalid/t.jpg"}}}}}},
                          {"user", {{"username", "artist" + std::to_string(i % 4)}}}, {"faceCount", 100 + i}};
      if (!o.license.empty()) a["license"] = o.license;
      for (const auto& t : o.tags) a["tags"].push_back({{"name", t}, {"slug", t}});
      metadata[o.group][o.uid] = a;
      m.objects.push_back(o);
    }
    write_gzip(m.root / "object-paths.json.gz", paths.dump());
    fs::create_directories(m.root / "metadata");
    for (const auto& [group, objects] : metadata) write_gzip(m.root / "metadata" / (group + ".json.gz"), objects.dump());
    m.captions = base / "Cap3D_automated_Objaverse.csv";  // no header row, as Cap3D ships it
    std::string csv;
    for (const MockObject& o : m.objects)
      if (!o.caption.empty()) csv += csv_line({o.uid, o.caption});
    csv += csv_line({"ffffffffffffffffffffffffffffffff", "an object that is not in the folder"});
    std::ofstream(m.captions) << csv;
    return m;
  }();
  return mock;
}

// The paper-style filter: licences that allow training, no scenes or rooms by caption, no test
// objects by name (case-sensitive); dedupe off so that every input's outcome is its own.
std::string filter_config() {
  const std::string path = testing::process_scratch("filter_config") + "/filter.toml";
  std::ofstream(path) << R"(points = 256
dedupe = false
[[filters]]
field = "license"
in = ["by", "by-sa", "cc0"]
[[filters]]
field = "caption"
exclude = ['\bscene\b', '\broom\b']
ignore_case = true
[[filters]]
field = "name"
exclude = ['^test']
)";
  return path;
}

// Which rule drops `o`, computed here with std::regex, independently of prep's PCRE2 rules.
int expected_rule(const MockObject& o) {
  const std::set<std::string> allowed = {"by", "by-sa", "cc0"};
  if (!allowed.count(o.license)) return 1;  // a missing licence is dropped too
  if (std::regex_search(o.caption, std::regex(R"(\bscene\b|\broom\b)", std::regex::icase))) return 2;
  if (std::regex_search(o.name, std::regex("^test"))) return 3;
  return 0;
}

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

// Every KEY.json of the output's shards, by key.
std::map<std::string, nlohmann::json> sample_meta(const fs::path& out) {
  std::map<std::string, nlohmann::json> meta;
  const auto index = nlohmann::json::parse(read_file(out / "index.json"));
  for (const auto& s : index["shards"])
    for (const ShardMember& m : read_shard((out / s["name"].get<std::string>()).string()))
      if (m.name.size() > 5 && m.name.substr(m.name.size() - 5) == ".json") meta[m.name] = nlohmann::json::parse(m.data);
  return meta;
}

// Every member of the output's shards; KEY.json without `source` (it names the folder or the
// archive the file came from, the one thing that differs between them).
std::map<std::string, std::string> members_without_source(const fs::path& out) {
  std::map<std::string, std::string> members;
  const auto index = nlohmann::json::parse(read_file(out / "index.json"));
  for (const auto& s : index["shards"])
    for (const ShardMember& m : read_shard((out / s["name"].get<std::string>()).string())) {
      if (m.name.size() > 5 && m.name.substr(m.name.size() - 5) == ".json") {
        nlohmann::json j = nlohmann::json::parse(m.data);
        j.erase("source");
        members[m.name] = j.dump();
      } else {
        members[m.name] = m.data;
      }
    }
  return members;
}

class PrepMetadata : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(fs::is_directory(kCorpus)) << "development corpus missing: run scripts/fetch-corpus.sh"; }
};

TEST_F(PrepMetadata, AnObjaverseFolderKeepsItsUidsCaptionsAndLicencesAndTheFilterDropsExactlyItsRows) {
  const MockObjaverse& mock = mock_objaverse();
  ASSERT_EQ(mock.objects.size(), 24u);
  const std::string out = scratch("objaverse_prep");
  const auto r = run_cli("prep --quiet --threads 2 --input " + (mock.root / "glbs").string() + " --metadata " +
                         mock.captions.string() + " --config " + filter_config() + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  std::map<std::string, const MockObject*> by_uid;
  for (const MockObject& o : mock.objects) by_uid[o.uid] = &o;

  // Every sample: an Objaverse uid, its licence and caption (when it has them), name and tags.
  const auto meta = sample_meta(out);
  ASSERT_GT(meta.size(), 3u);
  for (const auto& [name, j] : meta) {
    const std::string uid = j.at("uid");
    ASSERT_TRUE(by_uid.count(uid)) << uid;
    const MockObject& o = *by_uid[uid];
    const nlohmann::json& m = j.at("metadata");
    EXPECT_EQ(m.at("license"), o.license) << uid;
    EXPECT_EQ(m.at("name"), o.name);
    EXPECT_EQ(m.at("tags"), nlohmann::json(o.tags));
    EXPECT_EQ(m.at("user"), "artist" + std::to_string(std::stoi(o.name.substr(o.name.find(' ') + 1)) % 4));
    EXPECT_FALSE(m.contains("thumbnails"));
    if (o.caption.empty()) {
      EXPECT_FALSE(m.contains("caption"));
    } else {
      EXPECT_EQ(m.at("caption"), o.caption);
    }
    EXPECT_EQ(expected_rule(o), 0) << uid << " should have been filtered";
  }
  // The filter's lines are exactly the objects the rules drop, each naming its rule.
  std::map<std::string, int> dropped;
  for (const auto& f : json_lines(read_file(out + "/failures.jsonl"))) {
    const std::string reason = f["reason"];
    if (f["stage"] == "filter" && reason.rfind("filter ", 0) == 0) dropped[f["uid"]] = reason[7] - '0';
    EXPECT_TRUE(by_uid.count(f["uid"])) << f.dump();
  }
  size_t expected_drops = 0;
  for (const MockObject& o : mock.objects) {
    const int rule = expected_rule(o);
    expected_drops += rule != 0;
    if (rule) {
      EXPECT_EQ(dropped[o.uid], rule) << o.uid << " " << o.name << " " << o.license << " " << o.caption;
    }
  }
  EXPECT_EQ(dropped.size(), expected_drops);
  EXPECT_GE(expected_drops, 8u);  // the fixture exercises every rule

  // The status table: one row per input, in input order, joined back by uid.
  const auto rows = json_lines(read_file(out + "/status.jsonl"));
  ASSERT_EQ(rows.size(), mock.objects.size());
  std::set<std::string> sample_uids;
  for (const auto& [name, j] : meta) sample_uids.insert(j["uid"].get<std::string>());
  for (size_t i = 0; i < rows.size(); ++i) {
    const nlohmann::json& row = rows[i];
    EXPECT_EQ(row["prep_input"], i);
    const std::string uid = row["uid"];
    ASSERT_TRUE(by_uid.count(uid));
    const MockObject& o = *by_uid[uid];
    if (o.license.empty()) {
      EXPECT_FALSE(row.contains("license"));
    } else {
      EXPECT_EQ(row["license"], o.license);
    }
    const std::string outcome = row["prep_outcome"];
    EXPECT_EQ(outcome == "sample", sample_uids.count(uid) == 1) << row.dump();
    if (expected_rule(o)) {
      EXPECT_EQ(outcome, "filtered");
    }
    if (outcome == "sample") {
      EXPECT_TRUE(meta.count(row["prep_key"].get<std::string>() + ".json")) << row.dump();
    } else {
      EXPECT_FALSE(row["prep_reason"].get<std::string>().empty());
    }
  }
  EXPECT_EQ(run_cli("verify " + out).code, 0);
}

TEST_F(PrepMetadata, TheSameSamplesFromTheFolderATarATarGzAndAZip) {
  const MockObjaverse& mock = mock_objaverse();
  const fs::path work = scratch("objaverse_archives");
  const std::string root = shell_quote(mock.root.string());
  run_shell("tar -C " + root + " -cf " + (work / "objects.tar").string() + " .");
  run_shell("tar -C " + root + " -czf " + (work / "objects.tar.gz").string() + " .");
  run_shell("cd " + root + " && /usr/bin/python3 -m zipfile -c " + (work / "objects.zip").string() + " glbs metadata object-paths.json.gz");
  const std::string args = " --metadata " + mock.captions.string() + " --config " + filter_config();
  const auto folder = run_cli("prep --quiet --threads 2 --input " + mock.root.string() + args + " --out " + (work / "folder").string());
  ASSERT_EQ(folder.code, 0) << folder.output;
  const auto want = members_without_source(work / "folder");
  ASSERT_GT(want.size(), 12u);
  const auto status_rows = [](const fs::path& out) {
    std::vector<nlohmann::json> rows = json_lines(read_file(out / "status.jsonl"));
    for (auto& r : rows) r.erase("path");
    return rows;
  };
  for (const char* archive : {"objects.tar", "objects.tar.gz", "objects.zip"}) {
    const fs::path out = work / (std::string(archive) + ".out");
    const auto r = run_cli("prep --quiet --threads 2 --input " + (work / archive).string() + args + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << archive << ": " << r.output;
    EXPECT_EQ(members_without_source(out), want) << archive;
    EXPECT_EQ(status_rows(out), status_rows(work / "folder")) << archive;
    for (const auto& [name, j] : sample_meta(out))  // the source names the archive member
      EXPECT_EQ(j["source"].get<std::string>().rfind((work / archive).string() + "/glbs/", 0), 0u) << j["source"];
    EXPECT_EQ(run_cli("verify " + out.string()).code, 0) << archive;
  }
  // Nothing of the extraction is left behind.
  const char* tmp = std::getenv("TMPDIR");
  for (const auto& e : fs::directory_iterator(tmp && *tmp ? tmp : "/tmp"))
    EXPECT_NE(e.path().filename().string().rfind("edgebench-archive-", 0), 0u) << e.path();
}

TEST_F(PrepMetadata, ACompressedOrBinaryFileThatIsNoKnownInputIsRefusedByName) {
  const fs::path work = scratch("refused_inputs");
  write_gzip(work / "scores.json.gz", R"({"a": 1})");
  std::ofstream(work / "model.bin", std::ios::binary) << std::string("\x01\x00\x02\x00garbage", 11);
  std::ofstream(work / "shapes.7z", std::ios::binary) << std::string("7z\xbc\xaf\x27\x1c\x00\x04", 8);
  const std::pair<const char*, const char*> cases[] = {
      {"scores.json.gz", "a gzip-compressed file"}, {"model.bin", "a binary file"}, {"shapes.7z", "a 7z archive"}};
  for (const auto& [name, what] : cases) {
    const auto r = run_cli("prep --quiet --input " + (work / name).string() + " --out " + (work / "out").string());
    EXPECT_EQ(r.code, 1) << name << ": " << r.output;
    EXPECT_NE(r.output.find((work / name).string() + ": " + what), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(work / "out" / "index.json"));
  }
}

TEST_F(PrepMetadata, ATrellisTableIsAManifestWhoseColumnsReachEverySampleAndTheStatusCsv) {
  const MockObjaverse& mock = mock_objaverse();
  const fs::path table = mock.root / "metadata.csv";  // local_path is relative to the table, as TRELLIS writes it
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < 8; ++i) {
    const MockObject& o = mock.objects[i];
    const std::string score = std::to_string(4.0 + 0.5 * double(i));
    rows.push_back({std::string(64 - o.uid.size(), 'a') + o.uid, "https://example.invalid/" + o.uid, "glbs/" + o.group + "/" + o.uid + ".glb",
                    score, nlohmann::json({"a \"thing\", made of wood", o.name}).dump()});
  }
  rows.push_back({std::string(64, 'b'), "https://example.invalid/missing", "", "9.0", "[]"});  // not downloaded
  std::string csv = csv_line({"sha256", "file_identifier", "local_path", "aesthetic_score", "captions"});
  for (const auto& row : rows) csv += csv_line(row);
  std::ofstream(table) << csv;
  const std::string config = scratch("trellis_config") + "/c.json";
  std::ofstream(config) << R"({"points": 256, "dedupe": false, "filters": [{"field": "aesthetic_score", "min": 5.5}]})";
  const std::string out = scratch("trellis_prep");
  const auto r = run_cli("prep --quiet --threads 2 --input " + table.string() + " --config " + config + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<CsvRow> status = parse_csv(read_file(out + "/status.csv"), "status.csv");
  ASSERT_EQ(status.size(), rows.size() + 1);
  const std::vector<std::string> header = {"uid", "path", "sha256", "file_identifier", "local_path", "aesthetic_score", "captions",
                                           "prep_input", "prep_outcome", "prep_samples", "prep_key", "prep_shard", "prep_stage", "prep_reason"};
  EXPECT_EQ(status[0].fields, header);
  const auto meta = sample_meta(out);
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::vector<std::string>& f = status[i + 1].fields;
    ASSERT_EQ(f.size(), header.size());
    EXPECT_EQ(f[0], rows[i][0]);  // the uid is the sha256
    for (size_t k = 0; k < 5; ++k) EXPECT_EQ(f[2 + k], rows[i][k]) << "row " << i << " column " << header[2 + k];
    const std::string& outcome = f[8];
    if (rows[i][2].empty()) {
      EXPECT_EQ(outcome, "failed");
      EXPECT_NE(f[13].find("not downloaded"), std::string::npos) << f[13];
    } else if (std::stod(rows[i][3]) < 5.5) {
      EXPECT_EQ(outcome, "filtered") << f[13];
      EXPECT_NE(f[13].find("aesthetic_score >= 5.5"), std::string::npos) << f[13];
    } else if (outcome == "sample") {
      const nlohmann::json& j = meta.at(f[10] + ".json");
      EXPECT_EQ(j["metadata"]["captions"], rows[i][4]);  // unchanged, as the table wrote it
      EXPECT_EQ(j["metadata"]["aesthetic_score"], rows[i][3]);
    }
  }
  EXPECT_EQ(run_cli("verify " + out).code, 0);
}

TEST_F(PrepMetadata, AMergeOfPartsWritesTheStatusTableOfOneRun) {
  const MockObjaverse& mock = mock_objaverse();
  const fs::path work = scratch("objaverse_parts");
  const std::string args = "prep --quiet --threads 2 --input " + mock.root.string() + " --metadata " + mock.captions.string() +
                           " --config " + filter_config();
  ASSERT_EQ(run_cli(args + " --out " + (work / "full").string()).code, 0);
  for (int part = 0; part < 3; ++part)
    ASSERT_EQ(run_cli(args + " --shard-index " + std::to_string(part) + " --num-shards 3 --out " + (work / ("p" + std::to_string(part))).string()).code, 0);
  const auto m = run_cli("merge " + (work / "p0").string() + " " + (work / "p1").string() + " " + (work / "p2").string() + " --out " +
                         (work / "merged").string());
  ASSERT_EQ(m.code, 0) << m.output;
  // The merge renumbers the parts' shards: every row but its shard is the full run's.
  const auto without = [](std::vector<nlohmann::json> rows, const char* field) {
    for (auto& r : rows) r.erase(field);
    return rows;
  };
  const auto merged_rows = json_lines(read_file(work / "merged" / "status.jsonl"));
  EXPECT_EQ(without(merged_rows, "prep_shard"), without(json_lines(read_file(work / "full" / "status.jsonl")), "prep_shard"));
  EXPECT_EQ(without(json_lines(read_file(work / "merged" / "samples.jsonl")), "shard"),
            without(json_lines(read_file(work / "full" / "samples.jsonl")), "shard"));
  const auto merged_meta = sample_meta(work / "merged");
  for (const auto& row : merged_rows)
    if (row["prep_outcome"] == "sample") {
      EXPECT_TRUE(fs::exists(work / "merged" / row["prep_shard"].get<std::string>())) << row.dump();
      EXPECT_TRUE(merged_meta.count(row["prep_key"].get<std::string>() + ".json")) << row.dump();
    }
  EXPECT_EQ(json_lines(read_file(work / "full" / "status.jsonl")).size(), mock.objects.size());
  // A status table that no longer says what the shards hold fails verify.
  std::ofstream(work / "full" / "status.jsonl", std::ios::app) << "{}\n";
  const auto v = run_cli("verify " + (work / "full").string());
  EXPECT_NE(v.code, 0);
  EXPECT_NE(v.output.find("status.jsonl"), std::string::npos) << v.output;
}

TEST_F(PrepMetadata, AGlbDeclaringMoreFacesThanMaxInputFacesIsRefusedFromItsJson) {
  const MockObjaverse& mock = mock_objaverse();
  const std::string config = scratch("declared_config") + "/c.json";
  std::ofstream(config) << R"({"points": 64, "dedupe": false, "max_input_faces": 60})";
  const std::string out = scratch("declared_prep");
  const auto r = run_cli("prep --quiet --threads 2 --input " + mock.root.string() + " --config " + config + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  std::map<std::string, std::string> reasons;
  for (const auto& f : json_lines(read_file(out + "/failures.jsonl"))) reasons[f["uid"]] = f["reason"];
  size_t refused = 0;
  for (const MockObject& o : mock.objects) {
    const std::string glb = (mock.root / "glbs" / o.group / (o.uid + ".glb")).string();
    const size_t triangles = load_mesh(glb, {.keep_attributes = false}).face_count();  // assimp's count
    const std::string declared = "too many faces in the file (" + std::to_string(triangles) + " declared > 60)";
    if (triangles > 60) {
      EXPECT_EQ(reasons[o.uid], declared) << o.uid;
      ++refused;
    } else {
      EXPECT_EQ(reasons[o.uid].find("declared"), std::string::npos) << reasons[o.uid];
    }
  }
  EXPECT_GE(refused, 8u);
  EXPECT_LT(refused, mock.objects.size());
}

TEST(PrepFilters, TheExampleConfigLoadsAndBadRulesAreRefusedByNumber) {
  const PrepConfig example = load_prep_config(std::string(EDGEBENCH_SOURCE_DIR) + "/docs/examples/edgerunner_filter.toml");
  check_prep_config(example);
  EXPECT_EQ(example.filters.size(), 5u);
  EXPECT_EQ(example.max_faces, 4000u);
  const auto refused = [](const std::string& filters) {
    PrepConfig c;
    try {
      apply_prep_config_json(c, R"({"filters": )" + filters + "}", "c.json");
      check_prep_config(c);
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused(R"([{"field": "a", "in": ["x"]}, {"field": "caption", "exclude": ["(unclosed"]}])").find("filter 2"), std::string::npos);
  EXPECT_NE(refused(R"([{"measure": "colour", "max": 1}])").find("unknown measure 'colour'"), std::string::npos);
  EXPECT_NE(refused(R"([{"field": "a"}])").find("no condition"), std::string::npos);
  EXPECT_NE(refused(R"([{"field": "a", "measure": "faces", "max": 1}])").find("exactly one"), std::string::npos);
  EXPECT_NE(refused(R"([{"field": "a", "in": ["x"], "colour": 1}])").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(refused(R"([{"measure": "faces", "include": ["x"]}])").find("a measure is a number"), std::string::npos);
  EXPECT_EQ(refused(R"([{"field": "a", "in": ["x"]}])"), "");
}

FilterRule rule_on(const std::string& field, const std::string& measure = "") {
  FilterRule r;
  r.field = field, r.measure = measure;
  return r;
}

TEST(PrepFilters, ValuesListsAndMissingFieldsFollowTheDocumentedRules) {
  std::vector<FilterRule> rules(1);
  auto drops = [&](const std::string& metadata) {
    InputItem item{"uid", "/data/Chair_scan.glb", {}, {}, metadata};
    const FieldFilter filter(rules);
    return !filter.refusal(item).empty();
  };
  rules[0] = rule_on("score"), rules[0].min = 5.5;
  EXPECT_FALSE(drops(R"({"score": "5.5"})"));
  EXPECT_TRUE(drops(R"({"score": "5.4"})"));
  EXPECT_TRUE(drops(R"({"score": "5.5 stars"})"));  // not a number in full
  EXPECT_TRUE(drops(R"({})"));                        // missing: nothing shows it passes
  EXPECT_FALSE(drops(R"({"score": 7})"));
  rules[0] = rule_on("tags"), rules[0].in = {"chair"};
  EXPECT_FALSE(drops(R"({"tags": ["table", "chair"]})"));  // one element is enough
  EXPECT_TRUE(drops(R"({"tags": ["table"]})"));
  rules[0] = rule_on("caption"), rules[0].exclude = {"\\bscene\\b"};
  EXPECT_FALSE(drops(R"({})"));  // exclude only: nothing to exclude
  EXPECT_TRUE(drops(R"({"caption": "a scene"})"));
  EXPECT_FALSE(drops(R"({"caption": "a Scene"})"));
  rules[0].ignore_case = true;
  EXPECT_TRUE(drops(R"({"caption": "a Scene"})"));
  rules[0].missing = "drop";
  EXPECT_TRUE(drops(R"({})"));
  rules[0] = rule_on("file_name"), rules[0].exclude = {"scan"};
  EXPECT_TRUE(drops(""));  // the file name, not the metadata
  rules[0] = rule_on("caption"), rules[0].include = {"(a+)+$"};  // backtracks without end on this text
  InputItem hostile{"uid", "x.glb", {}, {}, nlohmann::json({{"caption", std::string(40, 'a') + "!"}}).dump()};
  EXPECT_NE(FieldFilter(rules).refusal(hostile).find("match limit"), std::string::npos);
  FilterRule faces = rule_on("", "faces");
  faces.max = 10;
  EXPECT_NE(measure_refusal({faces}, {{"faces", 11}}).find("filter 1 (faces <= 10): faces = 11"), std::string::npos);
  EXPECT_EQ(measure_refusal({faces}, {{"faces", 10}}), "");
  EXPECT_NE(measure_refusal({faces}, nlohmann::json::object()).find("no faces"), std::string::npos);
}

TEST(Csv, FieldsWithCommasQuotesAndLineBreaksSurviveARoundTrip) {
  const std::vector<std::vector<std::string>> rows = {
      {"plain", "with, comma", "with \"quotes\"", "two\nlines", ""}, {"", "", "crlf\r\nend", "\"", ","}};
  std::string text;
  for (const auto& r : rows) text += csv_line(r);
  const std::vector<CsvRow> parsed = parse_csv(text, "t.csv");
  ASSERT_EQ(parsed.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(parsed[i].fields, rows[i]);
  EXPECT_EQ(parsed[1].line, 3u);  // the first row spans two lines
  EXPECT_THROW(parse_csv("a,\"open\n", "t.csv"), MeshError);
  EXPECT_THROW(parse_csv("a,\"closed\"x\n", "t.csv"), MeshError);
  EXPECT_EQ(parse_csv("\xEF\xBB\xBFuid,path\r\nx,y\r\n", "t.csv")[0].fields[0], "uid");  // a spreadsheet's BOM
}

}  // namespace
}  // namespace edgebench
