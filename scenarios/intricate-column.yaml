# Figs. 24-25: a figure-eight (Gerono lemniscate) leader path, three followers in a column.
# 200 s covers the whole path, both lobes (91.5 m at 0.5 m/s after the 2 s ramp; the leader
# passes the crossing, where the curvature changes sign, at 92 s and 184 s), and 8 m more.
name: intricate-column
description: "Figs. 24-25: a figure-eight (Gerono lemniscate) leader path, three followers in a column"
duration_s: 200
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: column, schedule: []}
leader:
  id: 0
  path: {geometry: {kind: lemniscate, amplitude_m: 15.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
initial_poses: {random: {radius_m: 3.0, min_separation_m: 2.6}}
metrics: {window_start_s: 20, settling_threshold_m: 0.1}

