# A quick batch for the batch tests: oracle planes, 6 s toward the bundled wall, sticks of
# 2-8 m/s from starts spread along it.
name: oracle_wall
world: ../../../worlds/wall.yaml
duration: 6
start: {position: [-12, 0, -2], yaw: 0}
goal: {position: [10, 0, -2], radius: 1}
pilot: {kind: careless, speed: 4}
perception: {mode: oracle}
batch:
  start_position: {min: [-12, -3, -2], max: [-12, 3, -2]}
  pilot_speed: {min: 2, max: 8}
