name: bad-radio
duration_s: 4
seed: 1
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: column}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
initial_poses: {random: {radius_m: 2.0, min_separation_m: 2.6}}
network:
  model: ns3
  links: [{from: '*', to: '*', loss: 0.1}]
  radio:
    standard: 80211n
    rate_mbps: 7
    tx_power_dbm: 40
    propagation: two-ray
    send_spread_ms: 25
    antenna: 2
    nakagami_m: 0.2
    pose_rate_hz: 30
