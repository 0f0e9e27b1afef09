objects:
  - type: mesh
    path: truncated.obj
