objects:
  - type: mesh
    path: lightwave_scene_null_read.lws
