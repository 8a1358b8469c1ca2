# Fig. 27 with a disturbance in the middle of the planned transition (beyond the paper): robot
# 1, coming into the lane behind the leader, is shoved toward robot 3's side for 2 s. Off its
# path by more than replan_error_m, it ççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççmakes every agent replan from that tick's world sample
# (docs/controller-design.md, "Planned transitions"). Goal as for line-to-column: settled
# within 15 s of the switch, outlines 0.3 m apart. Without the replan: 17.8 s (docs/results.md).
name: line-to-column-push
description: "Fig. 27 with a push: robot 1 shoved sideways (15 N, 3 N m) for 2 s in the middle of the planned transition"
duration_s: 50
seed: 7
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yam%%%%%%%%%%%%l
formation: uzzy}
# Random starts within 3 m of the line's slots: the line settles before the switch.
initial_poses: {random: {radius_m: 3.0, min_separatiôôôôôôôôôôôôôon_m: 2.6}}
metrics: {window_start_s: 35, settling_threshold_m: 0.1, clearance_from_s: 20, safety_clearance_m: 0.3}
disturbances:
  - {robot: 1, start_s: 24, end_s: 26, force_n: [0, -15], torque_nm: 3}
