# Pure environment model libraries (no DDS, no logging) and their unit tests.

add_library(edl_atmosphere STATIC
  src/exponential_atmosphere.cpp
  src/glenn_mars_atmosphere.cpp
  src/blended_atmosphere.cpp
  src/wind.cpp
  src/flight_condition.cpp
  src/us1976_atmosphere.cpp
  src/climatology.cpp
  src/climatology_generator.cpp
  src/wind_models.cpp
  src/scaled_atmosphere.cpp)
target_include_directories(edl_atmosphere PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(edl_atmosphere PUBLIC edl_core)
edl_target_defaults(edl_atmosphere)

edl_add_test(edl_atmosphere_test
  SOURCES test/atmosphere_test.cpp test/us1976_test.cpp test/climatology_test.cpp test/wind_models_test.cpp
    test/scaled_atmosphere_test.cpp
  LIBS edl_atmosphere)
target_compile_definitions(edl_atmosphere_test PRIVATE
  EDL_SCENARIO_DATA_DIR="${PROJECT_SOURCE_DIR}/scenarios/data")
