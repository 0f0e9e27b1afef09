objects:
  - type: box
    size: [1, 1, 1]
    size: [2, 2, 2]
