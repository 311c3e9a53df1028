# edl_aero_config: scenario YAML -> aerodynamics model.
add_library(edl_aero_config STATIC src/aero_config.cpp)
target_include_directories(edl_aero_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(edl_aero_config PUBLIC edl_aero edl_config)
edl_target_defaults(edl_aero_config)

edl_add_test(edl_aero_config_test SOURCES test/aero_config_test.cpp LIBS edl_aero_config)
target_compile_definitions(edl_aero_config_test PRIVATE
  EDL_SCENARIO_DATA_DIR="${PROJECT_SOURCE_DIR}/scenarios/data")
