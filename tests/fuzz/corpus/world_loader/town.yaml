# Every bundled mesh and generator in one outdoor scene: three building blocks (OBJ, y-up), three
# trees (STL in centimetres, z-up), a free-standing wall with a window (PLY, NED), a hut made by
# the room generator, and a yard of random crates, on a ground plane.
name: town
seed: 7
objects:
  - type: ground
    size: 300.0
  - type: mesh
    name: block_a
    path: ../meshes/building_block.obj
    frame: y_up
    position: [30.0, -15.0, 0.0]
  - type: mesh
    name: block_b
    path: ../meshes/building_block.obj
    frame: y_up
    position: [30.0, 0.0, 0.0]
    rpy: [0.0, 0.0, 90.0]      # [deg] turned to face west
  - type: mesh
    name: tower
    path: ../meshes/building_block.obj
    frame: y_up
    scale: [1.0, 2.0, 1.0]     # twice as tall (file y is up)
    position: [45.0, 15.0, 0.0]
  - type: mesh
    name: tree_a
    path: ../meshes/tree_trunk.stl
    frame: enu
    scale: 0.01                # centimetres
    position: [12.0, 8.0, 0.0]
  - type: mesh
    name: tree_b
    path: ../meshes/tree_trunk.stl
    frame: enu
    scale: 0.01
    position: [16.0, 11.0, 0.0]
  - type: mesh
    name: tree_c
    path: ../meshes/tree_trunk.stl
    frame: enu
    scale: [0.01, 0.01, 0.015] # a taller one
    position: [19.0, 7.0, 0.0]
  - type: mesh
    name: window_wall
    path: ../meshes/wall_window.ply
    frame: ned
    position: [15.0, 0.0, 0.0]
  - type: room
    name: hut
    center: [-20.0, 20.0]
    yaw: 30.0
    size: [5.0, 4.0, 2.8]
    openings:
      - {wall: south, at: 0.0, width: 1.0, height: 2.0}
      - {wall: east, at: 1.0, width: 1.2, bottom: 1.0, height: 1.0}
      - {wall: west, at: -1.0, width: 1.2, bottom: 1.0, height: 1.0}
  - type: random_boxes
    name: crates
    count: 15
    size_min: [0.5, 0.5, 0.5]
    size_max: [1.5, 1.5, 1.5]
    yaw: [0.0, 90.0]
    area: {min: [5.0, -35.0], max: [25.0, -20.0]}
