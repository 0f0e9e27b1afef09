# Section V's scenario: one wall, the plane x = 0 with normal n0 = -e1 (it faces the vehicle,
# which starts at x = (-11, 0, 0) and flies north). A 1 m thick slab 200 m wide and 200 m high,
# centred on the origin's height; no ground, as in the paper.
name: wall
objects:
  - type: box
    name: wall
    size: [1.0, 200.0, 200.0]  # [m] thickness (x), width (y), height (z)
    position: [0.5, 0.0, 0.0]  # [m] its centre: the face toward the vehicle is at x = 0
