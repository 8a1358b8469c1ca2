# A run to watch and steer while it goes (the README's "A live run"): real time at 1x for ten
# minutes, the leader on a 20 m circle (wide enough for a line or a wedge), three fuzzy followers
# in a column, switches planned, the robots' links on the wire through the transport model
# (10 ms, no loss: `echelon net set` changes them while the run goes). Stop it with Ctrl-C: the
# results folder is complete up to then (metrics.json "ended": "interrupted").
name: live
description: "ten minutes in real time: leader on a 20 m circle, three followers, switch and impair it live"
duration_s: 600
seed: 7
timing: {mode: realtime, realtime_factor: 1, control_period_s: 0.02, physics_substeps: 20, torque_lifespan_s: 0.1}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: column, schedule: [], transition: planned}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 20.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
initial_poses: {random: {radius_m: 3.0, min_separation_m: 2.6}}
network:
  model: transport
  links: [{from: '*', to: '*', delay_ms: 10, loss: 0}]
  compensation: {max_age_s: 0.5}
metrics: {window_start_s: 20, settling_threshold_m: 0.1}
