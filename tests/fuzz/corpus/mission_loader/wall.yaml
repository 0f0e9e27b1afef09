# Section V's wall, with actuator limits: a careless pilot pushes at 6 m/s straight into the wall
# of worlds/wall.yaml (the plane x = 0, facing south), from 20 m in front of it, toward a goal
# 20 m behind it that it can never reach: the avoidance (and the braking envelope) must stop the
# vehicle in front of the wall and hold it there for the rest of the run.
name: wall
world: ../wall.yaml
duration: 20                 # [s]
seed: 1
start: {position: [-20, 0, -2], yaw: 0}   # 20 m south of the wall's face, facing it
goal: {position: [20, 0, -2], radius: 2, stop: true}   # behind the wall: the pilot keeps pushing
pilot:
  kind: careless
  speed: 6                   # [m/s]
perception:
  mode: lidar
# `hoverguard batch`: sticks from 2 to 12 m/s (beyond what the vehicle can stop from in its
# sensing range: the braking envelope must hold every one), starts spread 10 m along the wall.
batch:
  start_position: {min: [-20, -5, -2], max: [-20, 5, -2]}
  pilot_speed: {min: 2, max: 12}
