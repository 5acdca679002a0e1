cmake_minimum_required(VERSION 3.22)
project(shoal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SHOAL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SHOAL_BUILD_BENCH "Build the Google Benchmark suite" ON)
# Unity builds: each target's sources compile in batches of SHOAL_UNITY_BATCH files (the test
# files in batches of SHOAL_TEST_UNITY_BATCH), so that the headers and the template
# instantiations they share (Eigen, nlohmann-json, GoogleTest, httplib) are compiled once per
# batch instead of once per file. Every file-local name is therefore unique within its target. A
# batch rebuilds whole when one of its files changes: turn it off (-DSHOAL_UNITY=OFF) for a day of
# editing one file. docs/performance.md, "CI time".
option(SHOAL_UNITY "Compile each target's sources in batches (unity build)" ON)
set(SHOAL_UNITY_BATCH 30 CACHE STRING "Source files per unity batch of a library or program")
# Smaller, so that the test files (which compile after the command line, below) make two
# batches, one per core.
set(SHOAL_TEST_UNITY_BATCH 22 CACHE STRING "Test files per unity batch")
set(CMAKE_UNITY_BUILD ${SHOAL_UNITY})
set(CMAKE_UNITY_BUILD_BATCH_SIZE ${SHOAL_UNITY_BATCH})
# The run evaluates tens of millions of fractional powers as vectorised exp/log over Eigen
# arrays; building for the machine's own vector width (AVX2/AVX-512) roughly halves that cost.
# Turn off for binaries that must run elsewhere, or under valgrind (no AVX-512 there).
option(SHOAL_NATIVE "Compile for the building machine's CPU (-march=native)" ON)

# fuzz/ (scripts/fuzz.sh): libFuzzer targets under ASan and UBSan. Everything is compiled with
# coverage instrumentation (fuzzer-no-link) but the step's numeric kernels
# (fuzz/coverage-ignorelist.txt); only the fuzz executables link libFuzzer's main.
option(SHOAL_FUZZ "Build the libFuzzer targets of fuzz/ (clang only)" OFF)
if(SHOAL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SHOAL_FUZZ needs clang (scripts/fuzz.sh uses clang++-14)")
  endif()
  # The ignorelist's hash is on every compile line, so that a change of its content rebuilds
  # (Ninja and ccache see the command, not the files it names).
  set(SHOAL_COVERAGE_IGNORELIST ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/coverage-ignorelist.txt)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SHOAL_COVERAGE_IGNORELIST})
  file(SHA1 ${SHOAL_COVERAGE_IGNORELIST} SHOAL_COVERAGE_IGNORELIST_SHA1)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -fsanitize-coverage-ignorelist=${SHOAL_COVERAGE_IGNORELIST}
                      -DSHOAL_COVERAGE_IGNORELIST_SHA1=${SHOAL_COVERAGE_IGNORELIST_SHA1})
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)

set(SHOAL_WARNINGS -Wall -Wextra -Wpedantic)
# Test code (the GoogleTest suites, their support library and the fuzz targets they replay) is
# checks and set-up, not hot loops, so it is not optimised, in any build: its batches compile in
# 17-27 % less CPU at -O0 than at -O1 (and -O1 took half of -O3's), and under ASan + UBSan in
# less than half of -O2's, while the whole CTest suite's test time moved by 3 s of 200. The code
# under test keeps its build's flags (Release, or a sanitizer tree's), and so do the fuzz targets
# where they are fuzzed (fuzz/CMakeLists.txt).
set(SHOAL_TEST_OPTIONS ${SHOAL_WARNINGS} -O0)
# Eigen (with -march=native) and nlohmann/json take about 4 s each to parse, and nearly every
# source includes them through its headers: a build parses them once, into one precompiled
# header (shoal_pch, made below) that every library and the command line reuse, and once more
# with GoogleTest for the test code, which compiles at its own flags (shoal_test_pch). A header
# made at other flags would be refused by the compiler (docs/performance.md, "Build time").
function(shoal_precompile target)
  if(ARGN STREQUAL "TEST")
    target_precompile_headers(${target} REUSE_FROM shoal_test_pch)
  else()
    target_precompile_headers(${target} REUSE_FROM shoal_pch)
  endif()
endfunction()
if(SHOAL_NATIVE)
  add_compile_options(-march=native)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false positives inside its own avx512fintrin.h (_mm512_undefined_pd,
    # GCC PR 105593) wherever Eigen's AVX-512 kernels are inlined.
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
else()
  # Same bits on every x86-64: the pinned hashes of tests/test_pins.cpp are checked only here.
  add_compile_definitions(SHOAL_PORTABLE=1)
endif()

# The donors of the shared precompiled headers (shoal_precompile): an empty source each, compiled
# with the flags of the targets that reuse them.
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/pch_donor.cpp CONTENT
     "// The donor of a precompiled header shared by several targets (CMakeLists.txt).\n")
add_library(shoal_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/generated/pch_donor.cpp)
target_link_libraries(shoal_pch PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(shoal_pch PRIVATE ${SHOAL_WARNINGS})
target_precompile_headers(shoal_pch PRIVATE <Eigen/Dense> <nlohmann/json.hpp>)
add_library(shoal_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/generated/pch_donor.cpp)
target_link_libraries(shoal_test_pch PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(shoal_test_pch PRIVATE ${SHOAL_TEST_OPTIONS})
if(SHOAL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  target_link_libraries(shoal_test_pch PRIVATE GTest::gtest)
  target_precompile_headers(shoal_test_pch PRIVATE <Eigen/Dense> <nlohmann/json.hpp> <gtest/gtest.h>)
else()
  target_precompile_headers(shoal_test_pch PRIVATE <Eigen/Dense> <nlohmann/json.hpp>)
endif()

# control/: the article's algorithms, pure (Eigen only).
file(GLOB SHOAL_CONTROL_SOURCES CONFIGURE_DEPENDS control/*.cpp)
add_library(shoal_control STATIC ${SHOAL_CONTROL_SOURCES})
target_include_directories(shoal_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shoal_control PUBLIC Eigen3::Eigen)
target_compile_options(shoal_control PRIVATE ${SHOAL_WARNINGS})
shoal_precompile(shoal_control)

# sim/: plant, channel, disturbances, world, metrics, missions.
file(GLOB SHOAL_SIM_SOURCES CONFIGURE_DEPENDS sim/*/*.cpp)
add_library(shoal_sim STATIC ${SHOAL_SIM_SOURCES})
target_link_libraries(shoal_sim PUBLIC shoal_control nlohmann_json::nlohmann_json PkgConfig::MUPARSER)
target_compile_options(shoal_sim PRIVATE ${SHOAL_WARNINGS})
shoal_precompile(shoal_sim)

# record/: recordings in MCAP, written and read from the specification (zstd chunks, zlib's
# CRC-32), the recorder thread, replay and verify; a run's results as HDF5.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
file(GLOB SHOAL_RECORD_SOURCES CONFIGURE_DEPENDS record/*.cpp)
add_library(shoal_record STATIC ${SHOAL_RECORD_SOURCES})
target_link_libraries(shoal_record PUBLIC shoal_sim PkgConfig::ZSTD ZLIB::ZLIB)
# Results as HDF5 (record/h5_results.*, `shoal run --format h5`; Debian: libhdf5-dev).
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
target_link_libraries(shoal_record PRIVATE PkgConfig::HDF5)
target_compile_options(shoal_record PRIVATE ${SHOAL_WARNINGS})
shoal_precompile(shoal_record)

# foxglove/: `shoal serve --foxglove`, the live run over the foxglove.websocket.v1 protocol on
# the recording's channels. Debian's libwebsocketpp-dev over standalone asio (libasio-dev), both
# header-only; websocketpp 0.8.2 does not compile as C++20, so its one file is C++17 (no PCH).
find_path(SHOAL_WEBSOCKETPP_INCLUDE websocketpp/server.hpp REQUIRED)
find_path(SHOAL_ASIO_INCLUDE asio.hpp REQUIRED)
file(GLOB SHOAL_FOXGLOVE_SOURCES CONFIGURE_DEPENDS foxglove/*.cpp)
add_library(shoal_foxglove STATIC ${SHOAL_FOXGLOVE_SOURCES})
target_link_libraries(shoal_foxglove PUBLIC shoal_record)
target_include_directories(shoal_foxglove SYSTEM PRIVATE ${SHOAL_WEBSOCKETPP_INCLUDE} ${SHOAL_ASIO_INCLUDE})
target_compile_options(shoal_foxglove PRIVATE ${SHOAL_WARNINGS})
shoal_precompile(shoal_foxglove)
set_source_files_properties(foxglove/websocket_server.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17"
                            SKIP_PRECOMPILE_HEADERS ON)

# study/: studies over many runs (`shoal compare`, `shoal sweep`) and their reports; sim holds
# no report text.
file(GLOB SHOAL_STUDY_SOURCES CONFIGURE_DEPENDS study/*.cpp)
add_library(shoal_study STATIC ${SHOAL_STUDY_SOURCES})
target_link_libraries(shoal_study PUBLIC shoal_sim)
target_compile_options(shoal_study PRIVATE ${SHOAL_WARNINGS})
shoal_precompile(shoal_study)
# `shoal sweep --mpi` (OpenMPI from Debian), on by default where CMake finds it.
# (The project is C++ only, so the CXX component: its target carries the C API shoal calls.)
find_package(MPI COMPONENTS CXX QUIET)
option(SHOAL_MPI "Build `shoal sweep --mpi` (needs an MPI implementation)" ${MPI_CXX_FOUND})
if(SHOAL_MPI)
  find_package(MPI COMPONENTS CXX REQUIRED)
  target_link_libraries(shoal_study PRIVATE MPI::MPI_CXX)
  target_compile_definitions(shoal_study PRIVATE SHOAL_HAVE_MPI=1)
endif()

# web/: the HTTP API (cpp-httplib). Debian's libcpp-httplib-dev is a compiled library with a
# pkg-config file and no CMake package; its Cflags (OpenSSL, zlib, Brotli switches) change the
# classes' layout, so they must reach every file that includes httplib.h.
find_package(httplib CONFIG QUIET)
if(TARGET httplib::httplib)
  set(SHOAL_HTTPLIB httplib::httplib)
else()
  pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
  set(SHOAL_HTTPLIB PkgConfig::HTTPLIB)
endif()
# The web console's page, compiled in as a raw string (web/console_page.hpp); editing the page
# re-runs this configure step.
set(SHOAL_CONSOLE_PAGE ${CMAKE_CURRENT_SOURCE_DIR}/assets/console/index.html)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SHOAL_CONSOLE_PAGE})
file(READ ${SHOAL_CONSOLE_PAGE} SHOAL_CONSOLE_PAGE_TEXT)
string(FIND "${SHOAL_CONSOLE_PAGE_TEXT}" ")shoal_page" SHOAL_PAGE_DELIMITER_USED)
if(NOT SHOAL_PAGE_DELIMITER_USED EQUAL -1)
  message(FATAL_ERROR "assets/console/index.html contains the raw-string delimiter )shoal_page")
endif()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/console_page.cpp @ONLY CONTENT [==[
// Generated by CMakeLists.txt from assets/console/index.html; edit that file instead.
#include "web/console_page.hpp"

namespace shoal {

std::string_view console_page() {
    return R"shoal_page(@SHOAL_CONSOLE_PAGE_TEXT@)shoal_page";
}

}  // namespace shoal
]==])
file(GLOB SHOAL_WEB_SOURCES CONFIGURE_DEPENDS web/*.cpp)
add_library(shoal_web STATIC ${SHOAL_WEB_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/generated/console_page.cpp)
target_link_libraries(shoal_web PUBLIC shoal_sim ${SHOAL_HTTPLIB})
target_compile_options(shoal_web PRIVATE ${SHOAL_WARNINGS})
shoal_precompile(shoal_web)

# ui/: the ImGui console and its GLFW window / OSMesa off-screen platforms (ui/CMakeLists.txt).
add_subdirectory(ui)

# fuzz/: the fuzz targets (replayed by the tests) and, with SHOAL_FUZZ, the fuzzers.
add_subdirectory(fuzz)

# app/: the command line.
file(GLOB SHOAL_APP_SOURCES CONFIGURE_DEPENDS app/*.cpp)
add_executable(shoal ${SHOAL_APP_SOURCES})
target_link_libraries(shoal PRIVATE shoal_web shoal_study CLI11::CLI11)
target_link_libraries(shoal PRIVATE shoal_ui)
target_link_libraries(shoal PRIVATE shoal_record shoal_foxglove)
target_compile_options(shoal PRIVATE ${SHOAL_WARNINGS})
shoal_precompile(shoal)
# The commit a sweep's sweep.json names: read at configure time, and configure re-runs when
# the checked-out commit moves.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE SHOAL_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SHOAL_COMMIT)
  set(SHOAL_COMMIT unknown)
else()
  foreach(ref HEAD logs/HEAD)
    execute_process(COMMAND git rev-parse --git-path ${ref} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                    OUTPUT_VARIABLE SHOAL_GIT_FILE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    get_filename_component(SHOAL_GIT_FILE ${SHOAL_GIT_FILE} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    if(EXISTS ${SHOAL_GIT_FILE})
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SHOAL_GIT_FILE})
    endif()
  endforeach()
endif()
target_compile_definitions(shoal PRIVATE SHOAL_VERSION="${PROJECT_VERSION}" SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
set_source_files_properties(app/sweep.cpp PROPERTIES COMPILE_DEFINITIONS SHOAL_COMMIT="${SHOAL_COMMIT}")
# The runner's thread and the parallel stages' pool (sim/engine/parallel.cpp) are std::thread.
find_package(Threads REQUIRED)
target_link_libraries(shoal_sim PUBLIC Threads::Threads)

if(SHOAL_BUILD_TESTS)
  # The test files compile in batches too (SHOAL_UNITY): each file alone spent most of its
  # compile on what every test file shares (GoogleTest's, nlohmann-json's and Eigen's
  # instantiations), so batching them cut the suite's compile CPU to about a third.
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${SHOAL_TEST_UNITY_BATCH})
  enable_testing()
  file(GLOB SHOAL_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  # tests/support/: what both test executables share (the golden-image comparison).
  add_library(shoal_test_support STATIC tests/support/golden.cpp)
  target_link_libraries(shoal_test_support PUBLIC shoal_ui GTest::gtest)
  target_compile_options(shoal_test_support PRIVATE ${SHOAL_TEST_OPTIONS})
  shoal_precompile(shoal_test_support TEST)
  target_compile_definitions(shoal_test_support PRIVATE SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_executable(shoal_tests ${SHOAL_TEST_SOURCES})
  target_link_libraries(shoal_tests PRIVATE shoal_web shoal_study GTest::gtest GTest::gtest_main)
  target_link_libraries(shoal_tests PRIVATE shoal_ui shoal_test_support)
  target_link_libraries(shoal_tests PRIVATE shoal_record shoal_foxglove)
  target_link_libraries(shoal_tests PRIVATE shoal_fuzz_console)
  target_compile_options(shoal_tests PRIVATE ${SHOAL_TEST_OPTIONS})
  shoal_precompile(shoal_tests TEST)
  target_compile_definitions(shoal_tests PRIVATE
    SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    SHOAL_BINARY="$<TARGET_FILE:shoal>")
  add_dependencies(shoal_tests shoal)
  include(GoogleTest)
  # The CompareReport tests read one `shoal compare` report (about 35 s of CPU, lawnmower-8 the
  # most of it) written once by the fixture test compare_report: CTest runs every discovered test
  # in a process of its own, so a report made in the suite's set-up would be made once per test.
  # Labels for `ctest -L`: unit (one process, no thread of its own beyond a runner's), integration
  # (servers, subprocesses, the console drawn, recordings on disk, whole missions run), e2e (the
  # command line and its scripts end to end) and browser (Chromium). `scripts/test.sh --quick`
  # runs unit and integration.
  set(SHOAL_INTEGRATION_SUITES
      Api*:Http*:LongPolls*:Runner*:Pacer*:Console*:RemoteConsole*:Replay*:Record*:Mcap*:CommandLine*:CompareCommand*:Cli*:Shipped*:Missions/*:PaperMission*:PaperLiteralMission*:LiteralMission*:TopologyBNoise*:PaperPins*:PathMission*:MessageAgeMission*:WorldThreads*:WorldDeterminism*:FuzzRegressions*:Sweep*:FleetReport*:RunReport*)
  gtest_discover_tests(shoal_tests DISCOVERY_TIMEOUT 60
                       TEST_FILTER "-CompareReport.*:${SHOAL_INTEGRATION_SUITES}"
                       PROPERTIES LABELS unit)
  gtest_discover_tests(shoal_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${SHOAL_INTEGRATION_SUITES}"
                       PROPERTIES LABELS integration)
  set(SHOAL_COMPARE_FIXTURE ${CMAKE_CURRENT_BINARY_DIR}/compare-fixture)
  add_test(NAME compare_report
           COMMAND bash -c "rm -rf \"$1\" && exec \"$0\" compare --out \"$1\""
                   $<TARGET_FILE:shoal> ${SHOAL_COMPARE_FIXTURE})
  set_tests_properties(compare_report PROPERTIES FIXTURES_SETUP compare_report TIMEOUT 600 LABELS e2e)
  gtest_discover_tests(shoal_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "CompareReport.*"
                       PROPERTIES FIXTURES_REQUIRED compare_report LABELS e2e
                                  ENVIRONMENT SHOAL_COMPARE_REPORT=${SHOAL_COMPARE_FIXTURE})
  # The tests of threads and parsing alone (the runner, the HTTP API and server, mission
  # loading), without the console and the command line: what scripts/sanitize.sh builds and runs
  # under ThreadSanitizer and AddressSanitizer. Not part of the default build, nor of CTest (the
  # same tests run in shoal_tests).
  add_executable(shoal_sanitizer_tests EXCLUDE_FROM_ALL
                 tests/test_api.cpp tests/test_runner.cpp tests/test_pins.cpp tests/test_http.cpp
                 tests/test_mission_json.cpp)
  # In two batches of about equal compile time (the files in this order), since the ASan phase
  # builds these alone: one batch would keep one core busy while the other waits.
  set_target_properties(shoal_sanitizer_tests PROPERTIES UNITY_BUILD_BATCH_SIZE 3)
  target_link_libraries(shoal_sanitizer_tests PRIVATE shoal_web GTest::gtest GTest::gtest_main)
  target_compile_options(shoal_sanitizer_tests PRIVATE ${SHOAL_TEST_OPTIONS})
  shoal_precompile(shoal_sanitizer_tests TEST)
  target_compile_definitions(shoal_sanitizer_tests PRIVATE SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # "No allocation per step": an executable of its own, since it replaces malloc (tests/alloc/).
  add_executable(shoal_alloc_tests tests/alloc/test_no_allocation.cpp)
  target_link_libraries(shoal_alloc_tests PRIVATE shoal_sim GTest::gtest GTest::gtest_main)
  target_compile_options(shoal_alloc_tests PRIVATE ${SHOAL_TEST_OPTIONS})
  target_compile_definitions(shoal_alloc_tests PRIVATE SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(shoal_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  # The recording tests alone (tests/test_record*.cpp, also in shoal_tests), for building only them.
  add_executable(shoal_record_tests EXCLUDE_FROM_ALL tests/test_record.cpp tests/test_record_mcap.cpp)
  target_link_libraries(shoal_record_tests PRIVATE shoal_record GTest::gtest GTest::gtest_main)
  target_compile_options(shoal_record_tests PRIVATE ${SHOAL_TEST_OPTIONS})
  target_compile_definitions(shoal_record_tests PRIVATE SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                                        SHOAL_BINARY="$<TARGET_FILE:shoal>")
  # The floors of docs/architecture.md: no include runs up a floor, and the engine (sim/engine/)
  # includes nothing of the mission's format, the live run or the reports.
  add_test(NAME include_floors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/include-floors.sh)
  # A real GLFW window under a virtual X server: opens, draws 30 frames, closes cleanly.
  add_test(NAME console_window_xvfb
           COMMAND xvfb-run -a $<TARGET_FILE:shoal> console ${CMAKE_CURRENT_SOURCE_DIR}/missions/paper.json --frames 30)
  set_tests_properties(console_window_xvfb PROPERTIES TIMEOUT 60)
  # `shoal serve` picks its console: a window with a display, the browser without one.
  add_test(NAME serve_console_modes
           COMMAND xvfb-run -a bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/serve-console-modes.sh
                   $<TARGET_FILE:shoal> ${CMAKE_CURRENT_SOURCE_DIR}/missions/paper.json)
  set_tests_properties(serve_console_modes PROPERTIES TIMEOUT 60)
  # `shoal sweep`: the smoke sweep byte for byte over --jobs, shards (GNU parallel) merged, MPI
  # ranks and kill -9 + --resume; the report script's statistics.
  add_test(NAME sweep_determinism
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/sweep-determinism.sh $<TARGET_FILE:shoal>
                   ${CMAKE_CURRENT_SOURCE_DIR}/missions/sweeps/smoke.json)
  set_tests_properties(sweep_determinism PROPERTIES TIMEOUT 300)
  add_test(NAME sweep_report_statistics
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/sweep_report.py --self-test)
  # The curl-only operator script of docs/api.md, against a real `shoal serve`.
  add_test(NAME live_edit_script
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/live-edit-example.sh $<TARGET_FILE:shoal>
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(live_edit_script PROPERTIES TIMEOUT 60)
  # python/shoal_client with Debian's python3 (its numpy, jsonschema), whatever python is first
  # on PATH: its pieces alone, one method per OpenAPI operation, every live answer against the
  # document's schemas, and the examples of examples/python/ against private servers.
  set(SHOAL_PYTHON_ENV "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}/python" "SHOAL=$<TARGET_FILE:shoal>")
  add_test(NAME python_client_unit
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/python-client-unit.py)
  add_test(NAME python_client_coverage
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/python-client-coverage.py
                   $<TARGET_FILE:shoal> ${CMAKE_CURRENT_SOURCE_DIR}/missions/paper.json)
  add_test(NAME openapi_live_responses
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/openapi-responses.py
                   $<TARGET_FILE:shoal> ${CMAKE_CURRENT_SOURCE_DIR})
  # `shoal run --format h5` read back with python3-h5py against the CSV of the same run.
  add_test(NAME h5_results
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/h5-results.py
                   $<TARGET_FILE:shoal> ${CMAKE_CURRENT_SOURCE_DIR}/missions/paper.json)
  set_tests_properties(h5_results PROPERTIES TIMEOUT 120 LABELS integration)
  foreach(example private_run parameter_study live_edit)
    add_test(NAME python_example_${example}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/examples/python/${example}.py
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endforeach()
  set_tests_properties(python_client_unit python_client_coverage openapi_live_responses
                       python_example_private_run python_example_parameter_study
                       PROPERTIES ENVIRONMENT "${SHOAL_PYTHON_ENV}")
  set_tests_properties(python_example_live_edit PROPERTIES
                       ENVIRONMENT "${SHOAL_PYTHON_ENV};SHOAL_TOKEN=python-example")
  set_tests_properties(python_client_coverage openapi_live_responses python_example_private_run
                       python_example_parameter_study python_example_live_edit PROPERTIES TIMEOUT 120)
  set_tests_properties(python_client_unit PROPERTIES LABELS unit)
  set_tests_properties(python_client_coverage openapi_live_responses PROPERTIES LABELS integration)
  set_tests_properties(python_example_private_run python_example_parameter_study
                       python_example_live_edit PROPERTIES LABELS e2e)
  # --autosave: kill -9 in a burst of edits leaves a whole mission at an accepted revision.
  add_test(NAME autosave_kill
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/autosave-kill.py
                   $<TARGET_FILE:shoal> ${CMAKE_CURRENT_SOURCE_DIR}/missions/paper.json)
  set_tests_properties(autosave_kill PROPERTIES TIMEOUT 120)
  # tests/mcap/: shoal's recordings checked by Foxglove's own reader, @mcap/core (pinned;
  # `npm ci` at test time), and damaged copies refused by it (docs/recordings.md).
  add_test(NAME mcap_independent_check
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/mcap/check.sh $<TARGET_FILE:shoal>
                   ${CMAKE_CURRENT_SOURCE_DIR}/missions/paper.json)
  set_tests_properties(mcap_independent_check PROPERTIES TIMEOUT 300)
  # tests/foxglove/: `shoal serve --foxglove` against Foxglove's own client, @foxglove/ws-protocol
  # (pinned; `npm ci` at test time): channels, a SceneUpdate decoded, a parameter set live.
  add_test(NAME foxglove_client
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/foxglove/check.sh $<TARGET_FILE:shoal>
                   ${CMAKE_CURRENT_SOURCE_DIR}/missions/paper.json)
  set_tests_properties(foxglove_client PROPERTIES TIMEOUT 300)
  set_tests_properties(include_floors sweep_report_statistics PROPERTIES LABELS unit)
  set_tests_properties(console_window_xvfb PROPERTIES LABELS integration)
  set_tests_properties(serve_console_modes sweep_determinism live_edit_script autosave_kill
                       mcap_independent_check foxglove_client PROPERTIES LABELS e2e)
  # tests/browser/: the web-served console through headless Chromium (DevTools protocol over a
  # pipe) against a real `shoal serve --headless` (tests/browser/README.md). An executable of its
  # own: every test starts a browser and a server, and they take one test at a time
  # (RESOURCE_LOCK), so that timing on a loaded CI machine stays as it is on a quiet one.
  pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
  file(GLOB SHOAL_BROWSER_TEST_SOURCES CONFIGURE_DEPENDS tests/browser/*.cpp)
  add_executable(shoal_browser_tests ${SHOAL_BROWSER_TEST_SOURCES})
  target_link_libraries(shoal_browser_tests PRIVATE shoal_test_support nlohmann_json::nlohmann_json
                        ${SHOAL_HTTPLIB} PkgConfig::TURBOJPEG GTest::gtest_main Threads::Threads)
  target_compile_options(shoal_browser_tests PRIVATE ${SHOAL_TEST_OPTIONS})
  shoal_precompile(shoal_browser_tests TEST)
  target_compile_definitions(shoal_browser_tests PRIVATE
    SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    SHOAL_BINARY="$<TARGET_FILE:shoal>")
  add_dependencies(shoal_browser_tests shoal)
  gtest_discover_tests(shoal_browser_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 120 RESOURCE_LOCK chromium LABELS browser)
endif()

if(SHOAL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB SHOAL_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  list(FILTER SHOAL_BENCH_SOURCES EXCLUDE REGEX "scale_run.cpp$")
  add_executable(shoal_bench ${SHOAL_BENCH_SOURCES})
  target_link_libraries(shoal_bench PRIVATE shoal_web benchmark::benchmark)
  target_compile_options(shoal_bench PRIVATE ${SHOAL_WARNINGS})
  shoal_precompile(shoal_bench)
  target_compile_definitions(shoal_bench PRIVATE SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # One point of scripts/bench-scale.sh per process (its own peak memory).
  add_executable(shoal_bench_scale bench/scale_run.cpp)
  target_link_libraries(shoal_bench_scale PRIVATE shoal_sim)
  target_compile_options(shoal_bench_scale PRIVATE ${SHOAL_WARNINGS})
  target_compile_definitions(shoal_bench_scale PRIVATE SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
