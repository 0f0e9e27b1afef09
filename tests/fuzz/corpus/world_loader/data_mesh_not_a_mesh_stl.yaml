objects:
  - type: mesh
    path: not_a_mesh.stl
