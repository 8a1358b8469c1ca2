# Robot loss and leader failover in process: the circle column, the leader's agent silent from
# 15 s (a crashed process), robot 2's from 30 s to 40 s (a hang it recovers from).
name: failover
description: leader on an 8 m circle, three fuzzy followers in a column; the leader dies at 15 s, robot 2 hangs 30-40 s
duration_s: 60
seed: 7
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
initial_poses: {random: {radius_m: 0.5, min_separation_m: 2.6}}
faults:
  loss_after_s: 0.5
  silent:
    - {robot: 0, from_s: 15}
    - {robot: 2, from_s: 30, to_s: 40}
metrics: {window_start_s: 50, settling_threshold_m: 0.1}
