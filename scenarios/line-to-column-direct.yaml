# Fig. 27 as the paper switches: at t = 20 s every follower's slot jumps to the column and the
# fuzzy planner chases it at once. Compared with the planned transition of line-to-column.yaml
# (docs/results.md); the same robots, starts and leader.
name: line-to-column-direct
description: "Fig. 27 with the paper's immediate switch: every follower chases its column slot at once"
duration_s: 50
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: line, schedule: [{at_s: 20, shape: column}], transition: direct}
leader:
  id: 0
  path: {geometry: {kind: line, length_m: 100}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
# Random starts within 3 m of the line's slots: the line settles before the switch.
initial_poses: {random: {radius_m: 3.0, min_separation_m: 2.6}}
metrics: {window_start_s: 35, settling_threshold_m: 0.1, clearance_from_s: 20, safety_clearance_m: 0.3}
