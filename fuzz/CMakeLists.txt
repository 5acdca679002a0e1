# fuzz/: the fuzz targets as plain functions of one input (shoal_fuzz_targets: fuzz/targets.hpp),
# which tests/test_regressions.cpp replays on every kept finding, and, with SHOAL_FUZZ (clang
# only, scripts/fuzz.sh), their libFuzzer executables and the dictionary generator.
# The console's target is a library of its own: only it needs ui/ (and OSMesa at run time).
add_library(shoal_fuzz_targets STATIC EXCLUDE_FROM_ALL
  support.cpp request_text.cpp mission_target.cpp patch_target.cpp api_target.cpp
  expression_target.cpp recording_target.cpp)
target_include_directories(shoal_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shoal_fuzz_targets PUBLIC shoal_web shoal_record)
# Test code where the tests replay them (with the test code's precompiled header); in the
# fuzzers' tree, the code fuzzed, at the libraries' flags.
if(SHOAL_FUZZ)
  set(SHOAL_FUZZ_TARGET_OPTIONS ${SHOAL_WARNINGS})
  set(SHOAL_FUZZ_TARGET_PCH "")
else()
  set(SHOAL_FUZZ_TARGET_OPTIONS ${SHOAL_TEST_OPTIONS})
  set(SHOAL_FUZZ_TARGET_PCH TEST)
endif()
target_compile_options(shoal_fuzz_targets PRIVATE ${SHOAL_FUZZ_TARGET_OPTIONS})
shoal_precompile(shoal_fuzz_targets ${SHOAL_FUZZ_TARGET_PCH})
target_compile_definitions(shoal_fuzz_targets PRIVATE SHOAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_library(shoal_fuzz_console STATIC EXCLUDE_FROM_ALL console_target.cpp)
target_link_libraries(shoal_fuzz_console PUBLIC shoal_fuzz_targets shoal_ui)
target_compile_options(shoal_fuzz_console PRIVATE ${SHOAL_FUZZ_TARGET_OPTIONS})
shoal_precompile(shoal_fuzz_console ${SHOAL_FUZZ_TARGET_PCH})

if(SHOAL_FUZZ)
  set(SHOAL_FUZZ_TARGETS mission patch api console expression recording)
  foreach(name ${SHOAL_FUZZ_TARGETS})
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    if(name STREQUAL "console")
      target_link_libraries(fuzz_${name} PRIVATE shoal_fuzz_console)
    else()
      target_link_libraries(fuzz_${name} PRIVATE shoal_fuzz_targets)
    endif()
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_executable(fuzz_make_dictionary make_dictionary.cpp)
  target_link_libraries(fuzz_make_dictionary PRIVATE shoal_web)
  target_compile_options(fuzz_make_dictionary PRIVATE ${SHOAL_WARNINGS})
  # The recording target's seeds: short recordings of the paper mission (scripts/fuzz.sh).
  add_executable(fuzz_make_recordings make_recordings.cpp)
  target_link_libraries(fuzz_make_recordings PRIVATE shoal_record)
  target_compile_options(fuzz_make_recordings PRIVATE ${SHOAL_WARNINGS})
  target_compile_definitions(fuzz_make_recordings PRIVATE SHOAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_custom_target(shoal_fuzzers DEPENDS fuzz_make_dictionary fuzz_make_recordings)
  foreach(name ${SHOAL_FUZZ_TARGETS})
    add_dependencies(shoal_fuzzers fuzz_${name})
  endforeach()
endif()
