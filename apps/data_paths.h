#pragma once
// Where the executable finds its bundled data (worlds, meshes, missions, the schema in
// worlds/README.md): installed, <prefix>/share/hoverguard next to <prefix>/bin/hoverguard;
// in a build tree, the source tree it was built from.

#include <string>

namespace hoverguard {

// The directory holding worlds/ and meshes/: <exe dir>/../share/hoverguard when it holds
// worlds/missions/forest.yaml, else the source tree compiled in (HOVERGUARD_SOURCE_DATA_DIR).
std::string BundledDataDir();

// BundledDataDir() + "/worlds/missions/forest.yaml": `hoverguard run`'s default mission.
std::string DefaultMissionPath();

// BundledDataDir() + "/worlds/README.md": the world and mission file schema.
std::string SchemaPath();

}  // namespace hoverguard
