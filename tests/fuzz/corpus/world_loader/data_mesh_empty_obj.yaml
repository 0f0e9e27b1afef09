objects:
  - type: mesh
    path: empty.obj
