name: bad-faults
duration_s: 8
seed: 11
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: column}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
initial_poses: {random: {radius_m: 0.5, min_separation_m: 2.6}}
faults: {loss_after_s: -1, silent: [{robot: 9, from_s: 5, to_s: 2}], restart: true}
