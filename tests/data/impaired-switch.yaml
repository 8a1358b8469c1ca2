# A planned switch over an impaired network (lockstep_equals_in_process.sh): 60 ms +- 20 ms,
# 20 % loss on every robot-to-robot link, bursts and duplicates from the leader, noise. The
# lockstep run over DDS must still equal the in-process run byte for byte.
name: impaired-switch
description: line abreast switched to a column at 6 s, planned, over a lossy and delayed network
duration_s: 16
seed: 21
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: line, schedule: [{at_s: 6, shape: column}], transition: planned}
leader:
  id: 0
  path: {geometry: {kind: line, length_m: 100}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
initial_poses: {random: {radius_m: 1.0, min_separation_m: 2.6}}
network:
  links:
    - {from: '*', to: '*', delay_ms: 60, jitter_ms: 20, loss: 0.2, noise: {position_m: 0.01}}
    - {from: 0, to: '*', delay_ms: 40, jitter_ms: 30, duplicate: 0.3,
       burst: {p_good_to_bad: 0.05, p_bad_to_good: 0.3, loss_good: 0.02, loss_bad: 0.8}}
  compensation: {max_age_s: 0.5}
metrics: {window_start_s: 12, settling_threshold_m: 0.1}
