# A pilot flying into the wall with the avoidance switched off (chi ~ 0, no braking envelope):
# the run must end in a collision, for the command-line tests.
name: no_avoidance_wall
world: ../../../worlds/wall.yaml
duration: 15
start: {position: [-8, 0, -2], yaw: 0}
goal: {position: [10, 0, -2], radius: 1}
pilot: {kind: careless, speed: 3}
avoidance:
  kappa_star: 1.0e-9
  braking: {enabled: false, derive: false, clamp_stick_speed: false}
perception: {mode: oracle}
