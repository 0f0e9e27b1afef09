objects:
  - type: box
  - type: ground
  - type: mesh
    path: two_parts.obj
    scale: -1
