objects:
  - type: forest
    density: .inf
