# worlds/missions/corridor.yaml flown by every registered law, paired (README, "The laws compared"):
# the same worlds, starts, sticks and noise per run index; oracle perception so that the
# comparison is about the laws, not the plane extraction.
name: corridor_laws
world: ../../corridor.yaml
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
  mode: oracle             # true planes; laws reading ranges get a noise-free scan along the lidar's rays
  lidar:
    min_range: 0.3           # [m]: the walls pass within 1 m
# `hoverguard batch`: starts spread over the corridor's mouth, sticks of 1.5-2.5 m/s.
batch:
  laws: [hua, none, px4_cp, px4_cp_velocity, ac_avoid, cbf, cbf_composite]
  start_position: {min: [-3.5, -0.6, -1.9], max: [-3.5, 0.6, -1.1]}
  pilot_speed: {min: 1.5, max: 2.5}
