#pragma once
// DIR/batch.json: which batch a directory holds — the mission file (path and a hash of its
// content), the batch seed, the number of runs, the laws every run index is flown with, and the
// shard. --resume and `hoverguard merge` compare manifests so that runs of different batches are
// never mixed. A manifest without "laws" (written before laws existed) reads as laws ["hua"].

#include <cstdint>
#include <string>
#include <vector>

namespace hoverguard {

struct BatchManifest {
  std::string mission_path;
  std::string mission_hash;  // FNV-1a 64 of the mission file's bytes, 16 hex digits
  std::uint64_t seed = 0;
  long runs = 0;  // run indices 0 .. runs-1; each flown once per law
  // The laws in the order flown and compared (the first is the reference of the paired
  // differences): the mission's batch.laws, or its avoidance.law alone.
  std::vector<std::string> laws;
  int shard_index = 1, shard_count = 1;

  std::string ToJson() const;
  // Same mission content, seed, runs, laws and shard count (the shard index may differ).
  bool SameBatchAs(const BatchManifest& other) const;
  // The first field that differs, for messages ("seed 1 vs 2"); "" when SameBatchAs.
  std::string Difference(const BatchManifest& other) const;
};

// FNV-1a 64 of the file's bytes; throws std::runtime_error naming the path when unreadable.
std::string HashFile(const std::string& path);
// Reads DIR/batch.json; throws std::runtime_error naming the file and the field when it is
// missing or malformed.
BatchManifest ReadManifest(const std::string& path);
// Writes it atomically (path.tmp, then rename); throws std::runtime_error naming the path.
void WriteManifest(const std::string& path, const BatchManifest& manifest);

}  // namespace hoverguard
