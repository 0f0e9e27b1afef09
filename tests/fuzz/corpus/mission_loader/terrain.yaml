# Flying low along a valley: a careless pilot flies at 5 m/s from 4.5 m above the valley floor of
# worlds/terrain.yaml, at its south end, straight toward a goal 240 m north, 4.5 m above the floor
# there. The floor rises 2.5 % to the north, so the straight line keeps about 4.5 m of height,
# except over the 1.5 m hump at x = 130 (3 m); the valley's sides (20-35 degrees) stay at least
# 5 m to either side of the line. The start and goal lie above d* = 2.5 m from the ground: the
# avoidance acts only if the vehicle sinks toward the floor or drifts toward a side. Perception
# is the lidar's planes; every other field keeps its default (worlds/README.md).
name: terrain
world: ../terrain.yaml
duration: 70                 # [s]
seed: 1                      # lidar noise
start: {position: [0, 0, -5.25], yaw: 0}               # [m] NED: floor 0.75 m up + 4.5 m
goal: {position: [240, 0, -11.25], radius: 2, stop: true}  # floor 6.75 m up + 4.5 m
pilot:
  kind: careless             # flies straight at the goal (the mission's, by default)
  speed: 5                   # [m/s]
perception:
  mode: lidar
# `hoverguard batch`: a start and a goal anywhere across the middle 4 m of the valley, a stick of
# 3-6 m/s (the braking envelope clamps the stick to about 5.2 m/s for the lidar's range unless
# avoidance.braking.clamp_stick_speed is false), lidar noise 1-3 cm.
batch:
  start_position: {min: [0, -2, -5.25], max: [0, 2, -5.25]}
  goal_position: {min: [240, -2, -11.25], max: [240, 2, -11.25]}
  pilot_speed: {min: 3, max: 6}
  lidar_range_sigma: {min: 0.01, max: 0.03}
