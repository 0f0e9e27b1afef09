# worlds/missions/forest.yaml flown by every registered law, paired (README, "The laws compared"):
# the same worlds, starts, sticks and noise per run index; oracle perception so that the
# comparison is about the laws, not the plane extraction.
name: forest_laws
world: ../../forest.yaml
duration: 40                 # [s]
seed: 1                      # lidar noise
start: {position: [0, 0, -2], yaw: 0}              # [m] NED, [deg]: at rest, facing north
goal: {position: [60, 0, -2], radius: 2, stop: true}
pilot:
  kind: careless             # flies straight at the goal (the mission's, by default)
  speed: 4                   # [m/s]
perception:
  mode: oracle             # true planes; laws reading ranges get a noise-free scan along the lidar's rays
# `hoverguard batch`: each run a new forest (the world's generator reseeded), a start across the
# clearing, a goal anywhere on a 20 m wide line 60 m north, a stick of 3-4.5 m/s, lidar noise 1-3 cm.
batch:
  laws: [hua, none, px4_cp, px4_cp_velocity, ac_avoid, cbf, cbf_composite]
  world_seed: true
  start_position: {min: [0, -2, -2], max: [0, 2, -2]}
  goal_position: {min: [60, -10, -2], max: [60, 10, -2]}
  pilot_speed: {min: 3, max: 4.5}
  lidar_range_sigma: {min: 0.01, max: 0.03}
