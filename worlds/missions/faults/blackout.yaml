# The default mission (../forest.yaml, lidar) with a perception blackout: no scan is taken for
# 1.5 s from t = 3 s, at the default 4 m/s among the trunks (README "Faults"). The law flies on
# the planes it had; `hoverguard run` records the 15 scans dropped in summary.json's "faults".
name: forest_blackout
world: ../../forest.yaml
duration: 40
seed: 1
start: {position: [0, 0, -2], yaw: 0}
goal: {position: [60, 0, -2], radius: 2, stop: true}
pilot: {kind: careless, speed: 4}
perception: {mode: lidar}
faults:
  - kind: blackout
    start_s: 3        # [s]
    duration_s: 1.5   # [s]
