objects:
  - type: mesh
    path: garbage.stl
