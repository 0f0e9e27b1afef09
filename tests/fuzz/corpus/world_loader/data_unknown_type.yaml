objects:
  - type: box
  - type: pyramid
