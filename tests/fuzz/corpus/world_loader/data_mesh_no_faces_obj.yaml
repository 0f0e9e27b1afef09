objects:
  - type: mesh
    path: no_faces.obj
