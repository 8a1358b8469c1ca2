# A short circle column for the sweep test (tests/cli/sweep.sh): the window starts at 10 s.
name: sweep-circle
description: leader on an 8 m circle, three fuzzy followers in a column, 20 s
duration_s: 20
seed: 11
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: column}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
initial_poses: {random: {radius_m: 1.0, min_separation_m: 2.6}}
network:
  links: [{from: '*', to: '*', jitter_ms: 10}]
metrics: {window_start_s: 10, settling_threshold_m: 0.1}
