# The campaign report (`edl report DIR`, issue 12): the plotting script, copied
# beside the executables as build/bin/edl-report.py, and edl-terrain-sample,
# which evaluates a scenario's terrain (the terrain node's own parser, no DDS)
# on a lat/lon grid for the shaded relief under the landing dispersion.
add_executable(edl-terrain-sample terrain_sample.cpp)
edl_target_defaults(edl-terrain-sample)
target_link_libraries(edl-terrain-sample PRIVATE edl_terrain_config CLI11::CLI11 Threads::Threads)

set(EDL_REPORT_SCRIPT ${CMAKE_BINARY_DIR}/bin/edl-report.py)
add_custom_command(OUTPUT ${EDL_REPORT_SCRIPT}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/edl_report.py ${EDL_REPORT_SCRIPT}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/edl_report.py
  COMMENT "Copying edl_report.py to bin/edl-report.py")
add_custom_target(edl-report-script ALL DEPENDS ${EDL_REPORT_SCRIPT})

# Unit tests (Python unittest): the report on synthetic ledgers, and the
# terrain sampler against analytic terrain (sphere, tangent plane).
# Debian's interpreter, which has python3-numpy and python3-matplotlib (a
# python3 earlier on PATH, e.g. pyenv's, may lack them).
find_program(EDL_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(EDL_PYTHON3 NAMES python3 REQUIRED)
# (Split in two so that each stays well under 20 s: matplotlib draws ~25 pictures.)
add_test(NAME report_script_montecarlo
  COMMAND ${EDL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_report.py
    --script ${EDL_REPORT_SCRIPT} --terrain-sampler $<TARGET_FILE:edl-terrain-sample>
    -k east_north -k sigma_ellipse -k sample_covariance -k montecarlo)
add_test(NAME report_script_grid
  COMMAND ${EDL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_report.py
    --script ${EDL_REPORT_SCRIPT} --terrain-sampler $<TARGET_FILE:edl-terrain-sample>
    -k grid -k no_ledger)
add_test(NAME report_terrain_sample
  COMMAND ${EDL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_terrain_sample.py
    --terrain-sampler $<TARGET_FILE:edl-terrain-sample>)
set_tests_properties(report_script_montecarlo report_script_grid report_terrain_sample
  PROPERTIES LABELS unit TIMEOUT 120)
