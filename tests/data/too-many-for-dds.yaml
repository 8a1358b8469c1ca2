# 70 followers: more than a formation plan carries over DDS (tests/CMakeLists.txt); in
# process it runs.
name: too-many
description: "70 followers in a grid behind a straight leader"
duration_s: 2
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: grid}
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
  - {id: 41, controller: fuzzy}
  - {id: 42, controller: fuzzy}
  - {id: 43, controller: fuzzy}
  - {id: 44, controller: fuzzy}
  - {id: 45, controller: fuzzy}
  - {id: 46, controller: fuzzy}
  - {id: 47, controller: fuzzy}
  - {id: 48, controller: fuzzy}
  - {id: 49, controller: fuzzy}
  - {id: 50, controller: fuzzy}
  - {id: 51, controller: fuzzy}
  - {id: 52, controller: fuzzy}
  - {id: 53, controller: fuzzy}
  - {id: 54, controller: fuzzy}
  - {id: 55, controller: fuzzy}
  - {id: 56, controller: fuzzy}
  - {id: 57, controller: fuzzy}
  - {id: 58, controller: fuzzy}
  - {id: 59, controller: fuzzy}
  - {id: 60, controller: fuzzy}
  - {id: 61, controller: fuzzy}
  - {id: 62, controller: fuzzy}
  - {id: 63, controller: fuzzy}
  - {id: 64, controller: fuzzy}
  - {id: 65, controller: fuzzy}
  - {id: 66, controller: fuzzy}
  - {id: 67, controller: fuzzy}
  - {id: 68, controller: fuzzy}
  - {id: 69, controller: fuzzy}
  - {id: 70, controller: fuzzy}
initial_poses: {random: {radius_m: 0.5, min_separation_m: 2.6}}
