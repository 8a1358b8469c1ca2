name: bad
duration_s: -3
seed: 1
timing: {mode: warp, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: hexagon}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 1, controller: telepathy}
initial_poses: {random: {radius_m: 2.0, min_separation_m: 2.6}}
colour: blue
