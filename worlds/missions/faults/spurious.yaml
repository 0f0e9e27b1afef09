# Spurious lidar returns: 1% of the rays return from nothing within 2 m, for 10 s.
# The default mission (../forest.yaml: a careless pilot 60 m north at 4 m/s among the trunks)
# with lidar perception and one injected fault (README "Faults"). `hoverguard batch` varies the
# forest, the start, the goal and the stick as the default mission does, and draws the fault's
# start per run (recorded in runs.jsonl's "drawn"); the README's envelope changes its magnitude.
name: forest_spurious
world: ../../forest.yaml
duration: 40
seed: 1
start: {position: [0, 0, -2], yaw: 0}
goal: {position: [60, 0, -2], radius: 2, stop: true}
pilot: {kind: careless, speed: 4}
perception: {mode: lidar}
faults:
  - kind: spurious
    start_s: 3          # [s]
    duration_s: 10      # [s]
    probability: 0.01   # per ray
    max_range_m: 2      # [m] spurious ranges in [lidar min_range, min(2 m, the true range)]
batch:
  world_seed: true
  start_position: {min: [0, -2, -2], max: [0, 2, -2]}
  goal_position: {min: [60, -10, -2], max: [60, 10, -2]}
  pilot_speed: {min: 3, max: 4.5}
  lidar_range_sigma: {min: 0.01, max: 0.03}
  faults:
    - {fault: 0, field: start_s, min: 2, max: 12}
