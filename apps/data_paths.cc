#include "apps/data_paths.h"

#include <filesystem>
#include <system_error>

namespace hoverguard {

std::string BundledDataDir() {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path installed = self.parent_path().parent_path() / "share" / "hoverguard";
    if (fs::is_regular_file(installed / "worlds" / "missions" / "forest.yaml", error)) {
      return installed.string();
    }
  }
  return HOVERGUARD_SOURCE_DATA_DIR;
}

std::string DefaultMissionPath() { return BundledDataDir() + "/worlds/missions/forest.yaml"; }

std::string SchemaPath() { return BundledDataDir() + "/worlds/README.md"; }

}  // namespace hoverguard
