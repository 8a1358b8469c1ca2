# The circle column in real time (2x the wall clock): ticks follow the clock, a torque that
# comes late is applied late or not at all (lifespan 0.1 s of sim time), and a pose that comes
# late is read late: the followers compensate the age of what they read.
name: realtime-circle
description: leader on an 8 m circle, three fuzzy followers in a column, real time at 2x
duration_s: 30
seed: 5
timing: {mode: realtime, realtime_factor: 2, control_period_s: 0.02, physics_substeps: 20, torque_lifespan_s: 0.1}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: column}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
  - {id: 2, controller: fuzzy}
  - {id: 3, controller: fuzzy}
initial_poses: {random: {radius_m: 2.0, min_separation_m: 2.6}}
network: {compensation: {max_age_s: 0.5}}
metrics: {window_start_s: 20, settling_threshold_m: 0.1}
