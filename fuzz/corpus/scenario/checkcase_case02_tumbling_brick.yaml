# NESC atmospheric check case 2: Tumbling brick, no damping, no drag, over the rotating WGS-84 Earth.
# NASA/TM-2015-218675, "Check-Cases for Verification of 6-Degree-of-Freedom
# Flight Vehicle Simulations", Vol. II, C.1.2 (vehicle: Tables 4-5, all coefficients zero; Earth and
# gravity: Table 73). English units of the report converted exactly to SI
# (1 ft = 0.3048 m, 1 slug = 14.59390293720636 kg). Reference results: docs/validation.md.
name: case02_tumbling_brick
description: Tumbling brick, no damping, no drag, over the rotating WGS-84 Earth
seed: 1
planet:
  preset: earth          # WGS-84 ellipsoid, rotating, J2 gravitation (Table 73)
  shape: ellipsoid
  gravity: j2
time:
  dt_s: 0.01               # telemetry every 0.01 s (the report's data are at 0.1 s)
  max_time_s: 31
end:
  on: time
  time_s: 30
atmosphere:
  model: us1976
wind:
  model: none
vehicle:
  integrator: {method: rk4, substeps: 2}
  bodies:
    - name: brick              # 8 x 4 x 2.25 in, 5 lbm brick (Vol. II B.1.3, Tables 4-5)
      dof: 6
      mass_kg: 2.26796189586
      inertia_kgm2: {xx: 0.00256821747409, yy: 0.00842101103763, zz: 0.00975465593923}
      initial_state:
        lat_deg: 0
        lon_deg: 0
        alt_m: 9144              # 30,000 ft (the data; Tables 26-27 say 0 ft, the text 30,000 ft)
        v_ned_mps: [0, 0, 0]
        euler_deg: [0, 0, 0]
        w_body_degps: [10, 20, 30]   # inertial body rates p, q, r
terrain:
  model: reference         # height 0 on the planet's reference surface
instruments: {}
statemachine:             # one machine that only records the drop (no commands)
  machines:
    - name: phase
      initial: falling
      states:
        - name: falling
