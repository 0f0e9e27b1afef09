objects:
  - type: sphere
    radius: "0.5"
