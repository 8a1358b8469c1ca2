# Fig. 28 with a filter on the received leader data (not in the paper): the noise of noisy-leader,
# an alpha-beta filter in each follower (formation/reference_filter.hpp, gains 0.2 / 0.2 / 0.1).
name: noisy-leader-filtered
description: "Fig. 28 with the received leader data filtered in each follower (alpha-beta, gains 0.2, 0.2, 0.1)"
duration_s: 60
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation: {shapes_dir: ../config/formations, initial: column, schedule: []}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
initial_poses: {random: {radius_m: 3.0, min_separation_m: 2.6}}
metrics: {window_start_s: 20, settling_threshold_m: 0.1}
network:
  links: [{from: '*', to: '*', noise: {position_m: 0.05, heading_rad: 0.02, speed_mps: 0.05}}]
  filter: {position_gain: 0.2, heading_gain: 0.2, rate_gain: 0.1}
