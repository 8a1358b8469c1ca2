# impaired-switch.yaml with the poses carried by the ns-3 radio channel at a power that loses
# about half of them at these distances (3-7 m at -10 dBm: around ns-3's -82 dBm preamble
# detection threshold), so that a lockstep robot waits for exactly the samples ns-3 delivered.
name: radio-switch
description: line abreast switched to a column at 6 s, planned, over a weak 802.11a channel
duration_s: 16
seed: 21
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: line, schedule: [{at_s: 6, shape: column}], transition: planned}
leader:
  id: 0
  path: {geometry: {kind: line, length_m: 100}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
initial_poses: {random: {radius_m: 1.0, min_separation_m: 2.6}}
network:
  model: ns3
  radio: {standard: 80211a, rate_mbps: 6, tx_power_dbm: -10}
  compensation: {max_age_s: 0.5}
metrics: {window_start_s: 12, settling_threshold_m: 0.1}
