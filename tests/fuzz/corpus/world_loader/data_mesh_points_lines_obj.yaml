objects:
  - type: mesh
    path: points_lines.obj
