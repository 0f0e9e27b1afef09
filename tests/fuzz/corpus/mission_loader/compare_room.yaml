# worlds/missions/room.yaml flown by every registered law, paired (README, "The laws compared"):
# the same worlds, starts, sticks and noise per run index; oracle perception so that the
# comparison is about the laws, not the plane extraction.
name: room_laws
world: ../../room.yaml
duration: 30                 # [s]
seed: 7                      # the random stick and the lidar noise
start: {position: [-1.2, 0.8, -1.3], yaw: 0}   # clear of the column at (-1, -1) and the table
goal: none
pilot:
  kind: random
  frame: world
  random:
    mean: [0, 0, 0]          # [m/s]
    theta: 0.5               # [1/s]: the stick decorrelates over about 2 s
    sigma: 0.6               # [m/s] per axis
    vertical: false          # the vertical stick stays at mean[2] = 0: the height is held
    max_speed: 1.0           # [m/s]
avoidance:
  kappa_star: 24             # [1/s]
  d_star: 1.2                # [m]
perception:
  mode: oracle             # true planes; laws reading ranges get a noise-free scan along the lidar's rays
  lidar:
    min_range: 0.3           # [m]
    # A wide-field (OS0-class) lidar: 16 beams over +-45 deg. The default +-15 deg lidar cannot see
    # the lamp or the table once within 2.4 m of them (measured: 3 of 12 batch runs then rose from
    # above the table into the lamp).
    elevations_deg: [-45, -39, -33, -27, -21, -15, -9, -3, 3, 9, 15, 21, 27, 33, 39, 45]
# `hoverguard batch`: each run its own random stick (from the run's seed) and a start anywhere in
# a 0.6 m box clear of the furniture.
batch:
  laws: [hua, none, px4_cp, px4_cp_velocity, ac_avoid, cbf, cbf_composite]
  start_position: {min: [-1.5, 0.5, -1.4], max: [-0.9, 1.1, -1.2]}
