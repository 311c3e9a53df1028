# A landing-site trade study over synthetic terrain (the seed's Figure 13):
# the Pathfinder descent over the cratered synthetic terrain of
# pathfinder_terrain.yaml, its entry point moved on a 5 x 5 grid of
# latitude and longitude (about 6 km between sites on the ground), so the
# lander comes down on 25 different sites. `edl report --output NAME` draws
# contours of an output over the grid; the touchdown elevation shows the
# craters the sites fall in, the speed what the radar and rockets made of
# them.
name: landing_site_grid
scenario: ../pathfinder_terrain.yaml
seed: 42
set:
  run.publish: none
vary:
  grid:
    - key: vehicle.bodies[0].initial_state.lat_deg
      from: 22.53
      to: 22.73
      count: 5
    - key: vehicle.bodies[0].initial_state.lon_deg
      from: 338.07
      to: 338.27
      count: 5
outputs:
  - {name: touchdown_lat_deg, column: lander.lat_deg}
  - {name: touchdown_lon_deg, column: lander.lon_deg}
  - {name: touchdown_elevation_m, column: lander.alt_m}
  - {name: touchdown_speed_mps, column: lander.v_rel_mps}
  - {name: t_touchdown_s, event: touchdown}
  - {name: retro_burn_alt_m, column: lander.alt_m, event: "flight_train:retro"}
execution: {timeout_s: 600, max_attempts: 2}
