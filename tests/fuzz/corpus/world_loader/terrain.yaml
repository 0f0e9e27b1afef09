# A valley between hills, for flying low: meshes/valley_terrain.png, a 16-bit grid of 241 x 193
# samples 1.25 m apart (300 m north-south, 240 m east-west), heights in millimetres. The valley
# runs north along x = -30 .. 270 m, its floor 26 m wide, rising 2.5 % to the north (0 m at
# x = -30, 7.5 m at x = 270) with a 1.5 m hump at x = 130; its sides rise at 20-35 degrees to
# ridges 20-37 m above the floor, with rolling hills beyond. The line y = 0 stays over the floor
# (the floor's centre wanders 4 m either side of it). The formula and the checks of all this:
# tests/world/terrain_assets_test.cc.
name: terrain
objects:
  - type: heightmap
    name: valley
    path: ../meshes/valley_terrain.png
    cell_size: 1.25        # [m] between samples
    height_scale: 0.001    # [m] per grid unit
    origin: [120, 0, 0]    # [m] NED: the grid's centre, on the datum (height 0 at z = 0)
    anchor: center
