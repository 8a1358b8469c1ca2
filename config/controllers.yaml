# Controller parameters (docs/controller-design.md). Rule bases are FLL files in rules_dir.
rules_dir: rules
follower:
  max_reference_age_s: 0.5
  brake_speed_gain: 20.0        # N m per m/s
  brake_yaw_gain: 20.0          # N m per rad/s
  derivative_time_constant_s: 0.1
  heading_blend_speed_mps: 0.05
  approach_backward: true
  backward_catch_up_s: 2.0      # backward when the along-track error, taken up in this long,
  backward_hysteresis_mps: 0.05 #   needs more than this backward speed (forward: forward)
kinematic:                      # reconstruction of the paper's ref. [12]
  derivative_time_constant_s: 0.1
  heading_blend_speed_mps: 0.05
  approach_backward: false      # the literal Eq. (14)
  backward_catch_up_s: 2.0      # (used with approach_backward only)
  backward_hysteresis_mps: 0.05
  feedforward: true
  max_wheel_speed_radps: 30.0
desai:
  lookahead_m: 0.5
  heading_blend_speed_mps: 0.05
  distance_gain_per_s: 1.0
  bearing_gain_per_s: 1.0
  max_wheel_speed_radps: 30.0
tracker:                        # the leader
  k_x_per_s: 1.0
  k_y_per_m2: 2.0
  k_theta_per_m: 3.0
  min_heading_speed_mps: 0.1
chain:                          # a follower whose reference is another follower
  trust_error_m: 0.05           # that follower's slot error up to which its state is used
  ignore_error_m: 0.3           # from which its slot is used instead (blended in between)
velocity_loop:                  # tracker and kinematic baselines
  speed_gain_per_s: 4.0
  yaw_gain_per_s: 4.0
transition:                     # planned formation switches (formation.transition: planned)
  max_speed_mps: 1.5            # along a follower's S-curve
  max_accel_mps2: 0.8           # along the S-curve and the merge
  brake_mps2: 2.5               # the brake that starts every path (the actuators give ~3)
  max_yaw_rate_radps: 0.8
  max_yaw_accel_radps2: 1.0     # a turn on the spot
  merge_time_s: 2.0             # from rest onto the arriving slot
  clearance_m: 0.45             # planned gap between outlines (the safety distance is 0.3 m)
  min_clearance_m: 0.1          # none fits: the search again, down to this, before pursuit
  at_slot_m: 0.3                # closer to the new slot than this, and heading within
  at_slot_heading_rad: 0.5      #   this of its heading: keep station at once
  grid_s: 0.25                  # re-forming times tried, from the switch on
  horizon_s: 40.0
  check_step_s: 0.1
  replan_error_m: 0.15          # a follower pushed this far off its path: everyone replans
  replan_interval_s: 1.0        # at most this often
  input_timeout_s: 2.0          # every robot's state at the switch must arrive within this
