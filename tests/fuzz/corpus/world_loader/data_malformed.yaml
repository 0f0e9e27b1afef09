objects:
  - type: box
    size: [1, 2
  - type: ground
