# The furnished room of worlds/room.yaml (interior x in [-2.5, 2.5], y in [-2, 2], 2.6 m high,
# a door in the south wall, a table, a cabinet, a column and a lamp hanging from the ceiling):
# a random pilot (an Ornstein-Uhlenbeck stick of zero mean, 0.6 m/s per axis, at most 1 m/s)
# flies about at 1.3 m above the floor, between the table top (0.75 m) and the lamp (1.95 m),
# for 30 s, with no goal. Chi is sized to the room: d* = 1.2 m with kappa* = 24 holds the
# vehicle 0.87 m off a wall it is pushed at with the fastest stick (Lemma 1). Measured with the
# lidar stack, seeds 7-10: no collision, minimum clearance 0.22-0.41 m. With d* = 1.5 m the table
# top (0.75 m) and the lamp (1.95 m) both act on a vehicle between them and their sigma terms
# fight: clearance fell to 0.01 m (seed 7), and to a collision before a plane-extraction change.
name: room
world: ../room.yaml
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
  mode: lidar
  lidar:
    min_range: 0.3           # [m]
    # A wide-field (OS0-class) lidar: 16 beams over +-45 deg. The default +-15 deg lidar cannot see
    # the lamp or the table once within 2.4 m of them (measured: 3 of 12 batch runs then rose from
    # above the table into the lamp).
    elevations_deg: [-45, -39, -33, -27, -21, -15, -9, -3, 3, 9, 15, 21, 27, 33, 39, 45]
# `hoverguard batch`: each run its own random stick (from the run's seed) and a start anywhere in
# a 0.6 m box clear of the furniture.
batch:
  start_position: {min: [-1.5, 0.5, -1.4], max: [-0.9, 1.1, -1.2]}
