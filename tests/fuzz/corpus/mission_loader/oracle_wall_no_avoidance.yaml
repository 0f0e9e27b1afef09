# The same with the avoidance off (chi ~ 0, no braking envelope): the faster runs collide.
name: oracle_wall_no_avoidance
world: ../../../worlds/wall.yaml
duration: 6
start: {position: [-12, 0, -2], yaw: 0}
goal: {position: [10, 0, -2], radius: 1}
pilot: {kind: careless, speed: 4}
perception: {mode: oracle}
avoidance:
  kappa_star: 1.0e-9
  braking: {enabled: false, derive: false, clamp_stick_speed: false}
batch:
  pilot_speed: {min: 0.5, max: 4}
