# edl_pointmass: 3-DOF point-mass translational dynamics over a rotating
# spherical planet (pure C++, no DDS, no logging).
add_library(edl_pointmass STATIC
  src/mach_table.cpp
  src/local_atmosphere.cpp
  src/pointmass.cpp)
target_include_directories(edl_pointmass PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(edl_pointmass PUBLIC edl_core)
edl_target_defaults(edl_pointmass)

edl_add_test(edl_pointmass_test SOURCES test/pointmass_test.cpp LIBS edl_pointmass)
target_compile_definitions(edl_pointmass_test PRIVATE
  EDL_SCENARIO_DATA_DIR="${PROJECT_SOURCE_DIR}/scenarios/data")
