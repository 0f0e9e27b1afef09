# The default mission: a careless pilot flies at 4 m/s from the forest's clearing at the origin,
# 2 m above the ground, straight toward a goal 60 m north at the same height, through the trunks
# of worlds/forest.yaml. It ignores the trees: avoiding them is the avoidance law's job, on planes
# extracted from a 16-beam lidar's local map. Every other field keeps its default (worlds/README.md).
name: forest
world: ../forest.yaml
duration: 40                 # [s]
seed: 1                      # lidar noise
start: {position: [0, 0, -2], yaw: 0}              # [m] NED, [deg]: at rest, facing north
goal: {position: [60, 0, -2], radius: 2, stop: true}
pilot:
  kind: careless             # flies straight at the goal (the mission's, by default)
  speed: 4                   # [m/s]
perception:
  mode: lidar
# `hoverguard batch`: each run a new forest (the world's generator reseeded), a start across the
# clearing, a goal anywhere on a 20 m wide line 60 m north, a stick of 3-4.5 m/s, lidar noise 1-3 cm.
batch:
  world_seed: true
  start_position: {min: [0, -2, -2], max: [0, 2, -2]}
  goal_position: {min: [60, -10, -2], max: [60, 10, -2]}
  pilot_speed: {min: 3, max: 4.5}
  lidar_range_sigma: {min: 0.01, max: 0.03}
