# A profile pilot flying profile.csv in the heading frame (mission_loader_test).
world: world.yaml
pilot:
  kind: profile
  frame: heading
  profile: profile.csv
