# Benchmarks: run by hand (bench/lockstep.sh), reported in docs/performance.md.
add_executable(edl_bench_dds_roundtrip dds_roundtrip.cpp)
edl_target_defaults(edl_bench_dds_roundtrip)
target_link_libraries(edl_bench_dds_roundtrip PRIVATE edl_common)

# In-process dynamics: full Pathfinder-like entry per integrator, bodies x steps/s.
add_executable(edl_bench_dynamics dynamics_bench.cpp)
edl_target_defaults(edl_bench_dynamics)
target_link_libraries(edl_bench_dynamics PRIVATE edl_rigidbody benchmark::benchmark)
# The full Pathfinder entry in process (FlightDynamics + the environment's sample), per integrator.
add_executable(edl_bench_pathfinder pathfinder_bench.cpp)
edl_target_defaults(edl_bench_pathfinder)
target_link_libraries(edl_bench_pathfinder PRIVATE edl_dynamics_node edl_environment_node benchmark::benchmark)
target_compile_definitions(edl_bench_pathfinder PRIVATE EDL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Terrain generation throughput (docs/performance.md, "Terrain generation").
add_executable(edl_bench_terrain terrain_bench.cpp)
edl_target_defaults(edl_bench_terrain)
target_link_libraries(edl_bench_terrain PRIVATE edl_terrain_synth benchmark::benchmark)
# State-machine engine step, DOT text and Graphviz rendering (docs/performance.md).
add_executable(edl_bench_statemachine statemachine_bench.cpp)
edl_target_defaults(edl_bench_statemachine)
target_link_libraries(edl_bench_statemachine PRIVATE edl_statemachine_node benchmark::benchmark)
target_compile_definitions(edl_bench_statemachine PRIVATE EDL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Atmosphere, wind and aerodynamics model costs (docs/performance.md).
add_executable(edl_bench_aero aero_bench.cpp)
edl_target_defaults(edl_bench_aero)
target_link_libraries(edl_bench_aero PRIVATE edl_atmosphere edl_aero benchmark::benchmark)
target_compile_definitions(edl_bench_aero PRIVATE EDL_SCENARIO_DATA_DIR="${PROJECT_SOURCE_DIR}/scenarios/data")
# Terrain server: a shared-memory buffer switch (docs/performance.md, "Terrain server").
add_executable(edl_bench_terrain_buffer terrain_buffer.cpp)
edl_target_defaults(edl_bench_terrain_buffer)
target_link_libraries(edl_bench_terrain_buffer PRIVATE edl_terrain_view benchmark::benchmark)
# The idealised floor of the six-process step protocol (bench/lockstep.sh).
add_executable(edl_bench_protocol protocol_floor.cpp)
edl_target_defaults(edl_bench_protocol)
target_link_libraries(edl_bench_protocol PRIVATE edl_common)
