# The circle column in real time with the transport model (tests/integration/transport.sh):
# every robot's participant delays its peers' RTPS datagrams by 50 ms of wall-clock time and
# drops 20 % of them; the followers compensate the age of what they read.
name: transport-circle
description: leader on an 8 m circle, three fuzzy followers in a column, real time, 50 ms / 20 % on the wire
duration_s: 16
seed: 5
timing: {mode: realtime, realtime_factor: 1, control_period_s: 0.02, physics_substeps: 20, torque_lifespan_s: 0.1}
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
initial_poses: {random: {radius_m: 0.5, min_separation_m: 2.6}}
network:
  model: transport
  links: [{from: '*', to: '*', delay_ms: 50, loss: 0.2}]
  compensation: {max_age_s: 0.5}
metrics: {window_start_s: 5, settling_threshold_m: 0.1}
