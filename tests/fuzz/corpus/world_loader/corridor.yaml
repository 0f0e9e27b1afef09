# An indoor corridor with a corner: 30 m north from (-5, 0), a right turn, 20 m east; 3 m wide
# and 3 m high, with floor and ceiling, a door in the west wall of the first leg and a window in
# the north wall of the second.
name: corridor
objects:
  - type: corridor
    name: corridor
    start: [-5.0, 0.0]
    heading: 0.0            # [deg] first leg toward north
    legs: [30.0, 20.0]      # [m]
    turns: [right]
    width: 3.0
    height: 3.0
    wall_thickness: 0.2
    floor: true
    ceiling: true
    openings:
      - {leg: 0, side: left, at: 12.0, width: 1.0, bottom: 0.0, height: 2.1}  # a door, west
      - {leg: 1, side: left, at: 10.0, width: 1.5, bottom: 1.0, height: 1.2}  # a window, north
