# The column of circle-column-planned.yaml with the robots' poses carried by an 802.11a radio
# channel in ns-3 (network.model: ns3; docs/scenarios.md, "network.radio"): every robot an ad
# hoc node where the simulator has it, every pose sample a broadcast of its real size. At this
# formation's spacing (1-2 m) and power the channel loses almost nothing; the radio studies
# (tools/radio_study.py) spread the formation and crowd the channel.
name: radio-column
description: "The planned column with the poses carried by an ns-3 802.11a channel"
duration_s: 30
seed: 7
timing:
  mode: lockstep
  control_period_s: 0.02
  physics_substeps: 20
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation:
  shapes_dir: ../config/formations
  initial: column
  schedule: []
  transition: planned
leader:
  id: 0
  path:
    geometry: {kind: circle, radius_m: 8.0}
    speed: [[0, 0], [2, 0.5]]
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
initial_poses:
  random: {radius_m: 3.0, min_separation_m: 2.6}
network:
  model: ns3
  radio: {standard: 80211a, rate_mbps: 6, tx_power_dbm: 16, propagation: log-distance, exponent: 3.0}
  # A pose that left late in its period is read a tick later: the follower predicts it forward.
  compensation: {max_age_s: 0.5}
metrics:
  window_start_s: 20
  settling_threshold_m: 0.1
