# a key the forest's keep_out does not have
objects:
  - type: ground
  - type: forest
    keep_out: {center: [0, 0], radius: 5, margin: 1}
