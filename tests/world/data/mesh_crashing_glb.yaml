objects:
  - type: mesh
    path: gltf_binary_null_read.glb
