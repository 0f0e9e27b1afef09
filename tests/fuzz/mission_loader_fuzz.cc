// Fuzz harness: a mission file (YAML) loaded by LoadMissionFromString, its world and profile
// paths resolved in the bundled worlds/missions/ folder (the world itself is not loaded: that
// is world_loader_fuzz's). MissionLoadError is the only exception the loader may throw
// (src/mission/mission_loader.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include <spdlog/spdlog.h>

#include "src/mission/mission_loader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] { spdlog::set_level(spdlog::level::off); return true; }();
  (void)quiet;
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  try {
    const hoverguard::MissionConfig mission = hoverguard::LoadMissionFromString(
        yaml, "fuzz.yaml", hoverguard::fuzz::SourceDir() + "/worlds/missions");
    (void)mission.duration;
  } catch (const hoverguard::MissionLoadError&) {
  }
  return 0;
}
