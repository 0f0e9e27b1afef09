# A seeded Poisson forest north of the start point, on a ground plane. Trunks are vertical
# cylinders 12 m high; a 5 m disc around the start (the origin) is kept free of trunks.
name: forest
seed: 1
objects:
  - type: ground
    z: 0.0        # [m] NED depth of the ground
    size: 240.0   # [m] side of the square
  - type: forest
    name: trees
    density: 0.02           # trunks per m^2 (about 160 on the 100 m x 80 m area)
    radius: [0.15, 0.4]     # [m] uniform
    height: 12.0            # [m]
    area: {min: [-10.0, -40.0], max: [90.0, 40.0]}
    keep_out: {center: [0.0, 0.0], radius: 5.0}
    segments: 16
