#pragma once
// The mission file's `faults:` list and the `batch:` section's `faults:` variations (schema in
// worlds/README.md, "Faults"), read with the strict YAML readers of src/world/yaml_reader.h.
// Called by src/mission/mission_loader.cc only; yaml-cpp stays in the .cc files.

#include <vector>

#include "src/faults/fault_config.h"

namespace hoverguard {
namespace strict_yaml {
class MapReader;
}

// `faults:` of the mission's top mapping (absent: none). Each item: `kind` and the kind's
// parameters (fault_config.h); start_s, duration_s and the kind's magnitude are required, a
// parameter of another kind or an unknown key is refused, every value checked
// (FaultConfig::Validate) at its line. Throws strict_yaml::ReadError.
void ReadFaults(strict_yaml::MapReader& top, std::vector<FaultConfig>* faults);

// `faults:` of the `batch:` mapping: items {fault, field, min, max} (FaultVariation); the
// fault index and field are checked against the mission by MissionConfig::Validate.
void ReadFaultVariations(strict_yaml::MapReader& batch, std::vector<FaultVariation>* variations);

}  // namespace hoverguard
