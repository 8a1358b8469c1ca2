# A wedge of five followers behind a leader on an 8 m circle
name: wedge-five
description: "A wedge of five followers behind a leader on an 8 m circle"
duration_s: 60
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: wedge, schedule: []}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
  - {id: 4, controller: fuzzy}
  - {id: 5, controller: fuzzy}
initial_poses: {random: {radius_m: 3.0, min_separation_m: 2.6}}
metrics: {window_start_s: 20, settling_threshold_m: 0.1}

