# The corridor of worlds/corridor.yaml (3 m wide and high, floor at z = 0, ceiling at z = -3):
# 30 m north from (-5, 0), then a right turn and 20 m east. The careless pilot aims straight at a
# goal near the end of the second leg, so from the start its stick points into the first leg's
# east wall: the avoidance must slide the vehicle along that wall, round the inner corner and on
# down the second leg. Chi is narrowed to the corridor: d* = 1.2 m (less than the half-width, so
# the vehicle is free on the centreline), which at this pilot's speed holds it about 0.7 m
# (0.35 m of clearance) off a wall it is pushed at.
name: corridor
world: ../corridor.yaml
duration: 45                 # [s]
seed: 1
start: {position: [-3.5, 0, -1.5], yaw: 0}   # just inside the corridor's open south end, mid-height
goal: {position: [25, 18, -1.5], radius: 1.5, stop: true}   # round the corner, 2 m from the far end
pilot:
  kind: careless
  speed: 2                   # [m/s]
avoidance:
  kappa_star: 16             # [1/s]
  d_star: 1.2                # [m]
perception:
  mode: lidar
  lidar:
    min_range: 0.3           # [m]: the walls pass within 1 m
# `hoverguard batch`: starts spread over the corridor's mouth, sticks of 1.5-2.5 m/s.
batch:
  start_position: {min: [-3.5, -0.6, -1.9], max: [-3.5, 0.6, -1.1]}
  pilot_speed: {min: 1.5, max: 2.5}
