# A scenario whose formation folder holds a malformed pattern (tests/CMakeLists.txt).
name: short-circle
description: leader on an 8 m circle, three followers in a column, 8 s
duration_s: 8
seed: 11
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: bad-shapes, initial: column, schedule: [{at_s: 4, shape: line}]}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: kinematic-fuzzy}
  - {id: 3, controller: desai}
initial_poses: {random: {radius_m: 2.0, min_separation_m: 2.6}}
network:
  links: [{from: '*', to: '*', noise: {position_m: 0.02, heading_rad: 0.01}}]
disturbances: [{robot: 1, start_s: 2, end_s: 3, force_n: [0, 30], torque_nm: 5}]
