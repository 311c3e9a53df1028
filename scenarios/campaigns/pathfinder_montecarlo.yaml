# Mars Pathfinder entry, descent and landing: a 200-case Monte Carlo of the
# landing dispersion (docs/batch.md). `edl batch` runs it; `edl report` draws
# the landing ellipses, a histogram per output and each output against each
# input.
#
# Dispersions (1-sigma), after the Pathfinder pre-flight analyses (Spencer &
# Braun, "Mars Pathfinder Atmospheric Entry: Trajectory Design and
# Dispersion Analysis", J. Spacecraft Rockets 33(5), 1996: entry
# flight-path angle 0.1 deg 3-sigma class, mass and aerodynamic uncertainty
# of a few percent, density of 10-20 percent at altitude) and the MSL
# practice of dispersing density and aerodynamics as multiplying factors
# (Striepe et al., J. Spacecraft Rockets 43(2), 2006). Winds: a steady
# horizontal wind of 0 +/- 10 m/s east and north (correlated 0.3), on the
# diurnal-free sinusoid model.
name: pathfinder_montecarlo
scenario: ../pathfinder.yaml
seed: 19970704
cases: 200
set:
  run.publish: none                    # nothing on DDS: the case's files are its result
  wind.model: sinusoid
vary:
  montecarlo:
    - key: vehicle.bodies[0].initial_state.fpa_deg
      normal: {mean: -14.061, sigma: 0.033}
    - key: vehicle.bodies[0].mass_kg   # the backshell (with RAD): 146.3 kg nominal, 1 %
      normal: {mean: 146.3, sigma: 1.5}
    - key: vehicle.bodies[2].mass_kg   # the lander: 361.5 kg nominal, truncated at +/- 3 %
      truncated_normal: {mean: 361.5, sigma: 3.6, min: 350.7, max: 372.3}
    - key: vehicle.bodies[0].aero.scale        # every aerodynamic coefficient of the entry vehicle
      truncated_normal: {mean: 1.0, sigma: 0.03, min: 0.9, max: 1.1}
    - key: atmosphere.density_factor
      lognormal: {mu: 0.0, sigma: 0.08}        # median 1, about 8 % 1-sigma
    - keys: [wind.sinusoid.mean_east_mps, wind.sinusoid.mean_north_mps]
      correlated_normal: {mean: [0, 0], sigma: [10, 10], correlation: [[1, 0.3], [0.3, 1]]}
outputs:
  - {name: touchdown_lat_deg, column: lander.lat_deg}
  - {name: touchdown_lon_deg, column: lander.lon_deg}
  - {name: touchdown_speed_mps, column: lander.v_rel_mps}
  - {name: peak_decel_g, summary: peak_deceleration_g}
  - {name: peak_qbar_pa, summary: peak_dynamic_pressure_pa}
  - {name: t_parachute_s, event: parachute_deploy}
  - {name: mach_parachute, column: entry_vehicle.mach, event: parachute_deploy}
  - {name: qbar_parachute_pa, column: entry_vehicle.qbar_pa, event: parachute_deploy}
  - {name: t_touchdown_s, event: touchdown}
  # Great-circle distance [km] from the Pathfinder landing site, 19.13 N
  # 33.22 W (Golombek et al., Science 278, 1997), on the 3389.5 km sphere.
  - name: miss_km
    expr: >-
      2 * 3389.5 * asin(sqrt(pow(sin(deg2rad(touchdown_lat_deg - 19.13) / 2), 2)
      + cos(deg2rad(touchdown_lat_deg)) * cos(deg2rad(19.13))
      * pow(sin(deg2rad(touchdown_lon_deg + 33.22) / 2), 2)))
execution: {timeout_s: 300, max_attempts: 2}
resources:
  local: {}                            # one slot per core
