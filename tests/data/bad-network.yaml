# Every problem of a network section, one per line (integration.malformed_network_lists_every_problem).
name: bad-network
duration_s: 10
seed: 1
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../../config/robots/table1.yaml
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: column}
leader: {id: 0, path: {geometry: {kind: line, length_m: 50}, speed: [[0, 0], [2, 0.5]]}}
followers: [{id: 1, controller: fuzzy, start: {x_m: -3.5, y_m: 0, heading_deg: 0}}]
network:
  model: carrier-pigeon
  links:
    - {from: 0, to: 7, delay_ms: 100, bandwidth_kbps: 64}
    - {from: '*', to: '*', loss: 1.5}
    - {from: 0, to: 1, delay_ms: -5, jitter_ms: .nan}
    - {from: manager, to: 1, topic: plan, delay_ms: 10}
    - {from: 0, to: 1, loss: 0.1, burst: {p_good_to_bad: 0.1, p_bad_to_good: 2}, latency: 3}
