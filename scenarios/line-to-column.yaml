# Fig. 27: line abreast switched to a column at t = 20 s. The issue's goal: every follower
# within 0.1 m of its column slot by 35 s, outlines never closer than 0.3 m (metrics.json).
# The switch is a planned transition (beyond the paper; `transition: direct` is the paper's
# immediate switch): docs/controller-design.md, "Planned transitions".
name: line-to-column
description: "Fig. 27: straight leader at 0.5 m/s, three followers abreast, switched to a column at t = 20 s"
duration_s: 50
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: line, schedule: [{at_s: 20, shape: column}], transition: planned}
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
