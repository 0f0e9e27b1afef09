objects:
  - type: mesh
    path: truncated.ply
