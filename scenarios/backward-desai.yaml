# Fig. 30 with the third controller: the backward manoeuvre with Desai's l-psi baseline.
name: backward-desai
description: "Fig. 30 with Desai's l-psi baseline: the same circle, backward from t = 30 s"
duration_s: 70
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: column, schedule: []}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5], [30, 0.5], [34, -0.5]]}
followers:
  - {id: 1, controller: desai}
  - {id: 2, controller: desai}
  - {id: 3, controller: desai}
initial_poses: {random: {radius_m: 3.0, min_separation_m: 2.6}}
metrics: {window_start_s: 20, settling_threshold_m: 0.1}

