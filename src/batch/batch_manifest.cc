#include "src/batch/batch_manifest.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "src/batch/runs_journal.h"
#include "src/output/atomic_file.h"

namespace hoverguard {

std::string BatchManifest::ToJson() const {
  nlohmann::json j;
  j["mission"] = mission_path;
  j["mission_hash"] = mission_hash;
  j["seed"] = seed;
  j["runs"] = runs;
  j["laws"] = laws;
  j["shard"] = {{"index", shard_index}, {"count", shard_count}};
  return j.dump(2);
}

std::string BatchManifest::Difference(const BatchManifest& o) const {
  if (mission_hash != o.mission_hash) {
    return "mission " + mission_path + " (" + mission_hash + ") vs " + o.mission_path + " (" +
           o.mission_hash + ")";
  }
  if (seed != o.seed) return "seed " + std::to_string(seed) + " vs " + std::to_string(o.seed);
  if (runs != o.runs) return "runs " + std::to_string(runs) + " vs " + std::to_string(o.runs);
  if (laws != o.laws) {
    const auto list = [](const std::vector<std::string>& names) {
      std::string text;
      for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
      return "[" + text + "]";
    };
    return "laws " + list(laws) + " vs " + list(o.laws);
  }
  if (shard_count != o.shard_count) {
    return "shard count " + std::to_string(shard_count) + " vs " + std::to_string(o.shard_count);
  }
  return "";
}

bool BatchManifest::SameBatchAs(const BatchManifest& other) const {
  return Difference(other).empty();
}

std::string HashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::uint64_t h = 1469598103934665603ULL;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
    h ^= static_cast<unsigned char>(*it);
    h *= 1099511628211ULL;
  }
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(h));
  return text;
}

BatchManifest ReadManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read (not a batch directory?)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": malformed JSON: " + e.what());
  }
  BatchManifest m;
  auto field = [&](const char* name) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(name)) throw std::runtime_error(path + ": missing field " + name);
    return j[name];
  };
  try {
    m.mission_path = field("mission").get<std::string>();
    m.mission_hash = field("mission_hash").get<std::string>();
    m.seed = field("seed").get<std::uint64_t>();
    m.runs = field("runs").get<long>();
    m.laws = j.contains("laws") ? j["laws"].get<std::vector<std::string>>()
                                : std::vector<std::string>{kLawOfLinesWithoutLaw};
    if (m.laws.empty()) throw std::runtime_error(path + ": bad field: laws: empty");
    m.shard_index = field("shard").at("index").get<int>();
    m.shard_count = field("shard").at("count").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": bad field: " + e.what());
  }
  return m;
}

void WriteManifest(const std::string& path, const BatchManifest& manifest) {
  WriteFileAtomically(path, manifest.ToJson() + "\n");
}

}  // namespace hoverguard
