# Batch campaigns (`edl batch`, docs/batch.md): the campaign file and its
# cases (draws), the outputs taken from each run, the SQLite ledger and the
# launcher. No DDS: the cases are `edl run` processes.
find_package(SQLite3 REQUIRED)
add_library(edl_batch STATIC src/draws.cpp src/campaign.cpp src/outputs.cpp src/ledger.cpp src/launcher.cpp)
edl_target_defaults(edl_batch)
target_include_directories(edl_batch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(edl_batch PUBLIC edl_scenario_check edl_statemachine_engine nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3)

edl_add_test(edl_batch_test
  SOURCES test/draws_test.cpp test/campaign_test.cpp test/outputs_test.cpp test/ledger_test.cpp
  LIBS edl_batch SQLite::SQLite3)
target_compile_definitions(edl_batch_test PRIVATE EDL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
