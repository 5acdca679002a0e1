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
# The run evaluates tens of millions of fractional powers as vectorised exp/log over Eigen
# arrays; building for the machine's own vector width (AVX2/AVX-512) roughly halves that cost.
# Turn off for binaries that must run elsewhere, or under valgrind (no AVX-512 there).
option(SHOAL_NATIVE "Compile for the building machine's CPU (-march=native)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)

set(SHOAL_WARNINGS -Wall -Wextra -Wpedantic)
if(SHOAL_NATIVE)
  add_compile_options(-march=native)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false positives inside its own avx512fintrin.h (_mm512_undefined_pd,
    # GCC PR 105593) wherever Eigen's AVX-512 kernels are inlined.
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# control/: the article's algorithms, pure (Eigen only).
file(GLOB SHOAL_CONTROL_SOURCES CONFIGURE_DEPENDS control/*.cpp)
add_library(shoal_control STATIC ${SHOAL_CONTROL_SOURCES})
target_include_directories(shoal_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shoal_control PUBLIC Eigen3::Eigen)
target_compile_options(shoal_control PRIVATE ${SHOAL_WARNINGS})

# sim/: plant, channel, disturbances, world, metrics, missions.
file(GLOB SHOAL_SIM_SOURCES CONFIGURE_DEPENDS sim/*.cpp)
add_library(shoal_sim STATIC ${SHOAL_SIM_SOURCES})
target_link_libraries(shoal_sim PUBLIC shoal_control nlohmann_json::nlohmann_json PkgConfig::MUPARSER)
target_compile_options(shoal_sim PRIVATE ${SHOAL_WARNINGS})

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
file(GLOB SHOAL_WEB_SOURCES CONFIGURE_DEPENDS web/*.cpp)
add_library(shoal_web STATIC ${SHOAL_WEB_SOURCES})
target_link_libraries(shoal_web PUBLIC shoal_sim ${SHOAL_HTTPLIB})
target_compile_options(shoal_web PRIVATE ${SHOAL_WARNINGS})

# ui/: the ImGui console and its GLFW window / OSMesa off-screen platforms (ui/CMakeLists.txt).
add_subdirectory(ui)

# app/: the command line.
file(GLOB SHOAL_APP_SOURCES CONFIGURE_DEPENDS app/*.cpp)
add_executable(shoal ${SHOAL_APP_SOURCES})
target_link_libraries(shoal PRIVATE shoal_web CLI11::CLI11)
target_link_libraries(shoal PRIVATE shoal_ui)
target_compile_options(shoal PRIVATE ${SHOAL_WARNINGS})
target_compile_definitions(shoal PRIVATE SHOAL_VERSION="${PROJECT_VERSION}" SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
find_package(Threads REQUIRED)
target_link_libraries(shoal_sim PUBLIC Threads::Threads)

if(SHOAL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB SHOAL_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  add_executable(shoal_tests ${SHOAL_TEST_SOURCES})
  target_link_libraries(shoal_tests PRIVATE shoal_web GTest::gtest GTest::gtest_main)
  target_link_libraries(shoal_tests PRIVATE shoal_ui)
  target_compile_options(shoal_tests PRIVATE ${SHOAL_WARNINGS})
  target_compile_definitions(shoal_tests PRIVATE
    SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    SHOAL_BINARY="$<TARGET_FILE:shoal>")
  add_dependencies(shoal_tests shoal)
  include(GoogleTest)
  gtest_discover_tests(shoal_tests DISCOVERY_TIMEOUT 60)
  # A real GLFW window under a virtual X server: opens, draws 30 frames, closes cleanly.
  add_test(NAME console_window_xvfb
           COMMAND xvfb-run -a $<TARGET_FILE:shoal> console ${CMAKE_CURRENT_SOURCE_DIR}/missions/paper.json --frames 30)
  set_tests_properties(console_window_xvfb PROPERTIES TIMEOUT 60)
  # The curl-only operator script of docs/api.md, against a real `shoal serve`.
  add_test(NAME live_edit_script
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/live-edit-test.sh $<TARGET_FILE:shoal>
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(live_edit_script PROPERTIES TIMEOUT 60)
endif()

if(SHOAL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB SHOAL_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  add_executable(shoal_bench ${SHOAL_BENCH_SOURCES})
  target_link_libraries(shoal_bench PRIVATE shoal_sim benchmark::benchmark)
  target_compile_options(shoal_bench PRIVATE ${SHOAL_WARNINGS})
  target_compile_definitions(shoal_bench PRIVATE SHOAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
