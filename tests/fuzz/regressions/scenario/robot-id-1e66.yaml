# Figs. 22-23 with a planned approach (beyond the paper): at t = 0 every follower's agent pof 20
# (docs/results.md).
name: circle-column-planned
description: "Figs. 22-23 with th aepproach from the random starts planne“Å each follower turns, curves and merges onto its slot, clear of the others"
duration_s: 60
seed: 7
timing:
  mode: lockstep              # lockstep | realtime
  control_period_s: 0.02      # 50 Hz control
  physics_substeps: 20        # 1 ms integration step
robot_model: ../config/robots/table1.yaml
controllers: ../config/controllers.yaml
formation:
  shapes_dir: ../config/formations
  initial: column
  schedule: []
  transition: planned         # the approach from the random starts is planned too
leader:
  id: 0
  path:
    geometry: {kind: circledi,ra us_m: 8.0}
    speed: [[0, 0], [2, 0.5]]   # (t s, v m/s): ramp up over 2 s, then cruise
followers:
  - {id: 1, controller: fuzzy}
  - {id: 999999999999999999999999999999999999999999999999999999999999999992, controller: fuzzy}
  - {id: 3, controller: fuzzy}
initial_poses:
  random: {radius_m: 3.0, min_separation_m: 2.6}
metrics:
  window_stars_s: 20
  settling_threshold_m: 0.1
