# The experiments' goals (docs/results.md, "The issue's goals"), one list per scenario. CI
# asserts them over seeds 1-20 (tests/integration/experiment_goals.sh); tools/goals_study.sh
# reports them over 200 seeds that nothing was tuned on (mean, worst, the distribution).
# A goal bounds one value of metrics.json: `per: follower` takes the worst follower of a seed,
# `per: run` a value of the run (a dotted path). Bounds: below (<), at_most (<=), above (>).
circle-column:
  - {metric: settling_time_s, per: follower, below: 20.0, what: "every follower within 0.10 m of its slot by 20 s"}
  - {metric: rms_error_after_window_m, per: follower, below: 0.05, what: "RMS error from 20 s below 0.05 m"}
circle-column-planned:
  - {metric: settling_time_s, per: follower, below: 20.0, what: "every follower within 0.10 m of its slot by 20 s"}
  - {metric: rms_error_after_window_m, per: follower, below: 0.05, what: "RMS error from 20 s below 0.05 m"}
  - {metric: contact.smallest_clearance_m, per: run, above: 0.0, what: "outlines never touch, the approach included"}
grid-40:
  - {metric: settling_time_s, per: follower, below: 20.0, what: "40 followers in the grid, each within 0.10 m of its slot by 20 s"}
  - {metric: rms_error_after_window_m, per: follower, below: 0.05, what: "RMS error from 30 s below 0.05 m"}
line-to-column:
  - {metric: settling_time_s, per: follower, below: 35.0, what: "every follower within 0.10 m of its new slot within 15 s of the switch at 20 s"}
  - {metric: final_error_m, per: follower, below: 0.1, what: "still on its slot at the end"}
  - {metric: clearance.smallest_m, per: run, above: 0.3, what: "outlines at least 0.3 m apart from the switch on"}
line-to-column-push:
  - {metric: settling_time_s, per: follower, below: 35.0, what: "every follower within 0.10 m of its new slot within 15 s of the switch at 20 s, robot 1 shoved"}
  - {metric: final_error_m, per: follower, below: 0.1, what: "still on its slot at the end"}
  - {metric: clearance.smallest_m, per: run, above: 0.3, what: "outlines at least 0.3 m apart from the switch on"}
noisy-leader:
  - {metric: rms_error_after_window_m, per: follower, below: 0.30, what: "RMS error from 20 s below 0.30 m"}
  - {metric: max_error_after_window_m, per: follower, below: 0.80, what: "largest error from 20 s below 0.80 m"}
  - {metric: max_torque_nm, per: follower, at_most: 5.0, what: "torques within the 5 N m actuator limit (the actuator clamps them)"}
  - {metric: braking_ticks, per: follower, at_most: 0, what: "never a braking tick (no invalid or stale command)"}
noisy-leader-filtered:
  - {metric: rms_error_after_window_m, per: follower, below: 0.08, what: "RMS error from 20 s below 0.08 m with the filter"}
  - {metric: max_torque_nm, per: follower, at_most: 5.0, what: "torques within the 5 N m actuator limit"}
  - {metric: braking_ticks, per: follower, at_most: 0, what: "never a braking tick"}
