objects:
  - type: mesh
    path: nan_vertex.obj
