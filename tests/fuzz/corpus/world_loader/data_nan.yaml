objects:
  - type: box
    position: [0, .nan, 0]
