#pragma once
// What a batch varies between the runs of one mission (the mission file's `batch:` section,
// worlds/README.md), and how run i of a batch is made from the mission: deterministic in
// (batch seed, i) alone, so run i is the same whatever the number of jobs or shards, and any run
// replays alone (`hoverguard run MISSION --batch-seed S --run-index i`).
//
// Run i's seed is DeriveSeed(batch_seed, i) (src/world/generators.h); it becomes the mission's
// seed (lidar noise, random pilot). The varied values are drawn from a generator seeded with
// DeriveSeed(run_seed, 3), uniformly in each [min, max], in the order of MissionVariation's fields
// (mission_config.h), every
// field drawn whether enabled or not, so enabling one field does not change the others' draws.
// The faults' variations (batch.faults) are drawn last, from their own generator seeded with
// DeriveSeed(run_seed, 4), one uniform per item in order: faults[fault].<field> = min + u (max -
// min).

#include <cstdint>

#include "src/mission/mission_config.h"

namespace hoverguard {

std::uint64_t BatchRunSeed(std::uint64_t batch_seed, long index);

// The mission of run `index` of a batch with seed `batch_seed`: `base` with its seed, world seed
// and varied fields set. Validates the result (std::invalid_argument naming the field).
// The variation is base.batch.
MissionConfig MissionForRun(const MissionConfig& base, std::uint64_t batch_seed, long index);

}  // namespace hoverguard
