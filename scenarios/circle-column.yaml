# Figs. 22-23: a circular leader path, three followers in a column, random initial poses.
name: circle-column
description: leader on an 8 m circle at 0.5 m/s, three fuzzy followers in a column 3.5, 7 and 10.5 m behind it
duration_s: 60
seed: 7
timing:
  mode: lockstep              # lockstep | realtime
  control_period_s: 0.02      # 50 Hz control
  physics_substeps: 20        # 1 ms integration step
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation:
  shapes_dir: ../config/formations
  initial: column
  schedule: []
leader:
  id: 0
  path:
    geometry: {kind: circle, radius_m: 8.0}
    speed: [[0, 0], [2, 0.5]]   # (t s, v m/s): ramp up over 2 s, then cruise
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
initial_poses:
  random: {radius_m: 3.0, min_separation_m: 2.6}
metrics:
  window_start_s: 20
  settling_threshold_m: 0.1
