# Fig. 27: line abreast switched to a column at t = 20 s.
name: line-to-column
description: "Fig. 27: straight leader at 0.5 m/s, three followers abreast, switched to a column at t = 20 s"
duration_s: 50
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: line, schedule: [{at_s: 20, shape: column}]}
leader:
  id: 0
  path: {geometry: {kind: line, length_m: 100}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy, start: {x_m: 0, y_m: 3.5, heading_deg: 0}}
  - {id: 2, controller: fuzzy, start: {x_m: 0, y_m: -3.5, heading_deg: 0}}
  - {id: 3, controller: fuzzy, start: {x_m: 0, y_m: 7.0, heading_deg: 0}}
metrics: {window_start_s: 35, settling_threshold_m: 0.1}
