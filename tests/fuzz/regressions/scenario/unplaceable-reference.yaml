# Found by tools/soak.sh: robot 1 cannot be placed 5 m from the others within 1 m of its slot,
# and the loader then looked robot 2's reference (robot 1) up among the starts (std::out_of_range).
name: unplaceable
duration_s: 10
seed: 1
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: column-chain}
leader: {id: 0, path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5]]}}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
initial_poses: {random: {radius_m: 1.0, min_separation_m: 5.0}}
