#pragma once
// The avoidance laws a mission can fly (`avoidance.law` in the mission file), by name: one line
// each in law_registry.cc. A law is built from the mission's platform (MissionLawPlatform) and
// its own parameters, the mission file's `avoidance.<law>:` section (LawParameters, path
// "mission.avoidance.<law>"); "hua" is configured by the mission's avoidance fields instead.
// A new law registers with one line in LawRegistry():
//   {"name", PlatformLaw(MakeNameLaw)},   // MakeNameLaw(const LawPlatform&, const LawParameters&)

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "control/avoidance_law.h"
#include "src/mission/mission_config.h"

namespace hoverguard {

using LawFactory = std::function<std::unique_ptr<AvoidanceLaw>(
    const MissionConfig& mission, const LawPlatform& platform, const LawParameters& parameters)>;
using PlatformLawFactory = std::unique_ptr<AvoidanceLaw> (*)(const LawPlatform& platform,
                                                            const LawParameters& parameters);

struct RegisteredLaw {
  std::string name;
  LawFactory make;
};

// A factory that needs only the platform and its parameters.
LawFactory PlatformLaw(PlatformLawFactory make);

const std::vector<RegisteredLaw>& LawRegistry();

// What every law may build on, from the mission: dt_control = stack.dt x control_decimation, the
// stack's prefilter, max_horizontal_accel = sqrt((T_max/m)^2 - g^2) (T_max = 2 m g with the
// limits off), the shape's bounding radius, SensingRange(), 1 / lidar.rate_hz, the latency.
LawPlatform MissionLawPlatform(const MissionConfig& mission);

// Builds mission.avoidance.law with mission.avoidance.law_parameters. Throws
// std::invalid_argument naming the field and value for an unknown law
// ("mission.avoidance.law = 'x': unknown law (known: hua, none, px4_cp, ...)"), a bad parameter value, and a
// parameter the law did not read (LawParameters::RequireAllUsed).
std::unique_ptr<AvoidanceLaw> MakeMissionLaw(const MissionConfig& mission);

}  // namespace hoverguard
