# switch.yaml in real time (2x the wall clock): line abreast, switched to a wedge at run time by
# `echelon formation set`,
# with a planned transition: every agent plans it when the requested plan takes effect.
name: runtime-switch-realtime
description: straight leader at 0.5 m/s, three followers in a line until an operator asks for a wedge
duration_s: 40
seed: 3
timing: {mode: realtime, realtime_factor: 2, control_period_s: 0.02, physics_substeps: 20, torque_lifespan_s: 0.1}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: line, schedule: [], transition: planned}
leader:
  id: 0
  path: {geometry: {kind: line, length_m: 100}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy, start: {x_m: 0, y_m: 3.5, heading_deg: 0}}
  - {id: 2, controller: fuzzy, start: {x_m: 0, y_m: -3.5, heading_deg: 0}}
  - {id: 3, controller: fuzzy, start: {x_m: 0, y_m: 7.0, heading_deg: 0}}
metrics: {window_start_s: 34, settling_threshold_m: 0.1}
network: {compensation: {max_age_s: 0.5}}
