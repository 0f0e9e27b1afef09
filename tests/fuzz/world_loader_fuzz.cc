// Fuzz harness: a world file (YAML) loaded by LoadWorldFromString, mesh and grid paths resolved
// in the bundled worlds/ folder. The loader promises WorldLoadError for any bad input
// (src/world/world_loader.h): any other exception, a crash or a hang is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include <spdlog/spdlog.h>

#include "src/world/world_loader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] { spdlog::set_level(spdlog::level::off); return true; }();
  (void)quiet;
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  try {
    hoverguard::WorldLoadReport report;
    const hoverguard::WorldModel world = hoverguard::LoadWorldFromString(
        yaml, "fuzz.yaml", hoverguard::fuzz::SourceDir() + "/worlds", &report);
    (void)world.TriangleCount();
  } catch (const hoverguard::WorldLoadError&) {
  }
  return 0;
}
