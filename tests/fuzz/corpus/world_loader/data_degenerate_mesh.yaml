objects:
  - type: mesh
    path: degenerate.obj
