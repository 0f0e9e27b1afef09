# A mission whose vehicle mass is negative (mission_loader_test).
world: world.yaml
vehicle:
  mass: -2.5
