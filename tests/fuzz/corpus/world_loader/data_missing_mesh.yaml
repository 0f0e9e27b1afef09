objects:
  - type: mesh
    path: no_such_mesh.obj
