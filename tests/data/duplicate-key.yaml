name: duplicate-key
duration_s: 8
seed: 11
duration_s: 80
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: column}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy, id: 2}
