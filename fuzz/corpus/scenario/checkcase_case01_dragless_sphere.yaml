# NESC atmospheric check case 1: Dragless sphere dropped over the rotating WGS-84 Earth.
# NASA/TM-2015-218675, "Check-Cases for Verification of 6-Degree-of-Freedom
# Flight Vehicle Simulations", Vol. II, C.1.1 (vehicle: Tables 1-2, CD set to zero; Earth and
# gravity: Table 73). English units of the report converted exactly to SI
# (1 ft = 0.3048 m, 1 slug = 14.59390293720636 kg). Reference results: docs/validation.md.
name: case01_dragless_sphere
description: Dragless sphere dropped over the rotating WGS-84 Earth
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
    - name: sphere             # 1-slug, 6 in diameter cannonball (Vol. II B.1.1, Tables 1-2)
      dof: 6
      mass_kg: 14.5939029372
      inertia_kgm2: {xx: 4.88094461399, yy: 4.88094461399, zz: 4.88094461399}
      initial_state:
        lat_deg: 0               # geodetic
        lon_deg: 0
        alt_m: 9144              # 30,000 ft
        v_ned_mps: [0, 0, 0]     # at rest relative to the Earth
        euler_deg: [0, 0, 0]     # yaw, pitch, roll from local NED: x north, y east, z down
        w_body_degps: [0, 0, 0]   # inertial body rates (the report's tables list Earth-relative ones)
terrain:
  model: reference         # height 0 on the planet's reference surface
instruments: {}
statemachine:             # one machine that only records the drop (no commands)
  machines:
    - name: phase
      initial: falling
      states:
        - name: falling
