# The bundled forest (forest.yaml: a careless pilot at 4 m/s, 60 m north through the trunks) with
# Section IV's optical flow: phi_perp = -d_dot/d of each tracked plane is measured by an
# optical-flow sensor looking along the plane's -n (100 Hz, 0.05 1/s of noise per component)
# instead of computed from the plane and the vehicle's velocity, and the sigma filter is the
# paper's combination of telemetry and flow: Lemma 1 with d from the planes and d_dot = -phi_perp d
# (avoidance.mode: telemetry_optical_flow). Every other field is forest.yaml's.
name: forest_flow
world: ../forest.yaml
duration: 40                 # [s]
seed: 1                      # lidar and flow noise
start: {position: [0, 0, -2], yaw: 0}
goal: {position: [60, 0, -2], radius: 2, stop: true}
pilot:
  kind: careless
  speed: 4                   # [m/s]
avoidance:
  mode: telemetry_optical_flow
perception:
  mode: lidar
  flow: optical_flow         # phi_perp from the sensor below (geometry: -d_dot/d of the planes)
  optical_flow:
    rate_hz: 100             # [Hz]: measured every 5th control tick, held in between
    flow_sigma: 0.05         # [1/s] per component of the flow
    min_range: 0.1           # [m]
    max_range: 10            # [m]
