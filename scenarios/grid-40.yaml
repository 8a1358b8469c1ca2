# Scale (issue 16): 40 fuzzy followers in a grid of four columns behind a straight leader, from
# random starts near their slots. The grid is a pattern (config/formations/grid.yaml): one file
# for any fleet size. The planned transition does not scale to such a fleet yet (docs/results.md).
name: grid-40
description: "40 followers in a grid of four columns behind a straight leader at 0.5 m/s"
duration_s: 60
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: grid}
leader:
  id: 0
  path: {geometry: {kind: line, length_m: 100}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
  - {id: 4, controller: fuzzy}
  - {id: 5, controller: fuzzy}
  - {id: 6, controller: fuzzy}
  - {id: 7, controller: fuzzy}
  - {id: 8, controller: fuzzy}
  - {id: 9, controller: fuzzy}
  - {id: 10, controller: fuzzy}
  - {id: 11, controller: fuzzy}
  - {id: 12, controller: fuzzy}
  - {id: 13, controller: fuzzy}
  - {id: 14, controller: fuzzy}
  - {id: 15, controller: fuzzy}
  - {id: 16, controller: fuzzy}
  - {id: 17, controller: fuzzy}
  - {id: 18, controller: fuzzy}
  - {id: 19, controller: fuzzy}
  - {id: 20, controller: fuzzy}
  - {id: 21, controller: fuzzy}
  - {id: 22, controller: fuzzy}
  - {id: 23, controller: fuzzy}
  - {id: 24, controller: fuzzy}
  - {id: 25, controller: fuzzy}
  - {id: 26, controller: fuzzy}
  - {id: 27, controller: fuzzy}
  - {id: 28, controller: fuzzy}
  - {id: 29, controller: fuzzy}
  - {id: 30, controller: fuzzy}
  - {id: 31, controller: fuzzy}
  - {id: 32, controller: fuzzy}
  - {id: 33, controller: fuzzy}
  - {id: 34, controller: fuzzy}
  - {id: 35, controller: fuzzy}
  - {id: 36, controller: fuzzy}
  - {id: 37, controller: fuzzy}
  - {id: 38, controller: fuzzy}
  - {id: 39, controller: fuzzy}
  - {id: 40, controller: fuzzy}
initial_poses: {random: {radius_m: 0.5, min_separation_m: 2.6}}
metrics: {window_start_s: 30, settling_threshold_m: 0.1, clearance_from_s: 0, safety_clearance_m: 0.3}
