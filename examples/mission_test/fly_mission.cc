// One mission on hoverguard::sim: load, fly, print the verdict; exit 0 collision-free, 1 not.
#include <cstdio>
#include <exception>

#include "src/mission/mission_loader.h"
#include "src/mission/mission_runner.h"
#include "src/world/world_loader.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fly_mission MISSION.yaml\n");
    return 2;
  }
  try {
    const hoverguard::MissionConfig mission = hoverguard::LoadMission(argv[1]);
    const hoverguard::WorldModel world = hoverguard::LoadWorld(mission.world_file);
    const hoverguard::MissionResult r = hoverguard::RunMission(mission, world);
    std::printf("%s: %s, min clearance %.3f m, %.1f s\n", r.mission.c_str(),
                r.collided ? "COLLISION" : "collision-free", r.min_clearance_m, r.duration);
    return r.collided || !r.completed ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
