# edl_statemachine_engine: guard-expression language and concurrent state
# machine engine. Pure C++20: no DDS, no logging, no YAML.
add_library(edl_statemachine_engine STATIC
  src/expression.cpp
  src/engine.cpp)
target_include_directories(edl_statemachine_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(edl_statemachine_engine PUBLIC edl_core)
edl_target_defaults(edl_statemachine_engine)

edl_add_test(edl_sm_test
  SOURCES test/expression_test.cpp test/engine_test.cpp
  LIBS edl_statemachine_engine)
