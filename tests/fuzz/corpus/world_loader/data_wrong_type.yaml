objects:
  - type: cylinder
    radius: wide
