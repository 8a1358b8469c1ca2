# Fig. 26: circle, column of three; a 15 N push and a 3 N m yaw torque on two followers for 2 s at t = 30 s
name: disturbance
description: "Fig. 26: circle, column of three; a 15 N push and a 3 N m yaw torque on two followers for 2 s at t = 30 s"
duration_s: 60
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: column, schedule: []}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
initial_poses: {random: {radius_m: 3.0, min_separation_m: 2.6}}
metrics: {window_start_s: 20, settling_threshold_m: 0.1}
disturbances:
  - {robot: 1, start_s: 30, end_s: 32, force_n: [0, 15], torque_nm: 3}
  - {robot: 2, start_s: 30, end_s: 32, force_n: [15, 0], torque_nm: -3}
