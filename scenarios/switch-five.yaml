# Formation switches with five followers behind a straight leader (0.5 m/s): the template of
# tools/switch_study.sh, which replaces the shapes and the transition. As shipped: line abreast
# switched to a column at 25 s with a planned transition.
name: switch-five
description: "Five followers switched from one shape to another at 25 s on a straight line"
duration_s: 70
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: line, schedule: [{at_s: 25, shape: column}], transition: planned}
leader:
  id: 0
  path: {geometry: {kind: line, length_m: 200}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
  - {id: 4, controller: fuzzy}
  - {id: 5, controller: fuzzy}
initial_poses: {random: {radius_m: 3.0, min_separation_m: 2.6}}
metrics: {window_start_s: 50, settling_threshold_m: 0.1, clearance_from_s: 25, safety_clearance_m: 0.3}
