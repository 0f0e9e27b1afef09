# The safety envelope of the default vehicle in the bundled forest (README, "Safety envelopes"):
# worlds/missions/forest.yaml's flight (a careless pilot 60 m north through the trunks) at three
# trunk densities and a range of stick speeds, each cell a paired batch flown by every law, with
# oracle perception so that the envelope is about the laws (a lidar check: --vary perception=lidar).
#   hoverguard sweep worlds/missions/sweep/forest_envelope.yaml --runs 200 --out out/envelope
name: forest_envelope
world: ../../forest.yaml
duration: 40                 # [s]
seed: 1                      # lidar noise
start: {position: [0, 0, -2], yaw: 0}              # [m] NED, [deg]: at rest, facing north
goal: {position: [60, 0, -2], radius: 2, stop: true}
pilot:
  kind: careless             # flies straight at the goal
  speed: 4                   # [m/s]; swept below
perception:
  mode: oracle               # true planes; laws reading ranges get a noise-free scan along the lidar's rays
# Every run index: a new forest (the world's generator reseeded), a start across the clearing, a
# goal anywhere on a 20 m wide line 60 m north, lidar noise 1-3 cm; the same in every cell.
batch:
  world_seed: true
  start_position: {min: [0, -2, -2], max: [0, 2, -2]}
  goal_position: {min: [60, -10, -2], max: [60, 10, -2]}
  lidar_range_sigma: {min: 0.01, max: 0.03}
# `hoverguard sweep`: the grid (src/batch/sweep_grid.h): trunks per m^2 x stick speed [m/s] x law.
sweep:
  density: [0.01, 0.02, 0.04]
  speed: "2:10:2"
  law: [hua, none, cbf, cbf_composite, px4_cp, px4_cp_velocity, ac_avoid]
