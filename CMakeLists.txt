cmake_minimum_required(VERSION 3.25)
project(edl VERSION 0.1.0 DESCRIPTION "Distributed Entry, Descent and Landing simulator" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# All executables land in build/bin (tests too, under their own names).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# --- dependencies: all from Debian 12 packages (deploy/install-deps.sh) ---
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Warnings as errors for our own code (generated IDL code is exempt).
function(edl_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
    -Wconversion -Wno-sign-conversion -Werror)
endfunction()

include(GoogleTest)
enable_testing()

# A unit test beside its code: edl_add_test(NAME SOURCES... LIBS ...)
function(edl_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  edl_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/common/test/include)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services/environment)
add_subdirectory(services/dynamics)
add_subdirectory(services/terrain)
add_subdirectory(services/instruments)
add_subdirectory(services/statemachine)
add_subdirectory(orchestrator)
add_subdirectory(batch)
add_subdirectory(report)
add_subdirectory(tests)
add_subdirectory(bench)
# libFuzzer targets (clang only): cmake --preset fuzz.
option(EDL_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang; the fuzz preset)" OFF)
if(EDL_FUZZ)
  add_subdirectory(fuzz)
endif()
