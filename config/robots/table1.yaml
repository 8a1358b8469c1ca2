# The paper's Table 1 platform, with the wheel radius it leaves out (docs/errata.md, erratum 1)
# and the actuator limit chosen in docs/dynamics.md.
half_track_m: 0.75          # b
com_offset_m: 0.30          # d
platform_mass_kg: 30.0      # m_c
wheel_mass_kg: 1.0          # m_w
platform_inertia_kgm2: 15.625
wheel_spin_inertia_kgm2: 0.005
wheel_yaw_inertia_kgm2: 0.0025
wheel_radius_m: 0.1
max_torque_nm: 5.0
wheel_viscous_nms: 0.0
footprint_length_m: 2.0     # outline for collision checks, centred on the axle midpoint
footprint_width_m: 1.5
model: first-principles     # or: paper (Eq. (5) as printed)
# The motor drivers' command watchdog (docs/dynamics.md): no valid command for timeout_s and
# the drivers brake both wheels to a stop at about deceleration_mps2.
watchdog: {timeout_s: 0.1, deceleration_mps2: 1.0, settle_speed_mps: 0.05}
