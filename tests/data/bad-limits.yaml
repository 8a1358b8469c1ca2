name: bad-limits
duration_s: 1e9
seed: 11
timing: {mode: lockstep, control_period_s: 0.02, physics_substeps: 20}
robot_model:
  {half_track_m: 0.75, com_offset_m: 0.3, platform_mass_kg: 30, wheel_mass_kg: 1,
   platform_inertia_kgm2: 15.625, wheel_spin_inertia_kgm2: 0.005, wheel_yaw_inertia_kgm2: 0.0025,
   wheel_radius_m: 0.1, max_torque_nm: 5,
   watchdog: {timeout_s: -1, brake: 2}}
controllers: ../../config/controllers.yaml
formation: {shapes_dir: ../../config/formations, initial: column}
leader:
  id: 0
  path: {geometry: {kind: circle, radius_m: 8.0}, speed: [[0, 0], [2, 0.5]]}
followers:
  - {id: 1, controller: fuzzy}
