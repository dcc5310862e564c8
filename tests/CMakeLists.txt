# gtest suites mirror core/, render/, app/. Labels: unit (all), threaded (run under TSan).
file(GLOB TENDRIL_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cc)
add_executable(tendril_core_tests ${TENDRIL_CORE_TEST_SOURCES})
target_link_libraries(tendril_core_tests PRIVATE tendril_core tendril_alloc_counter GTest::gtest_main)
gtest_discover_tests(tendril_core_tests TEST_FILTER "-*Threaded*"
  PROPERTIES "LABELS;unit;LABELS;core" DISCOVERY_TIMEOUT 60)
# Suites named *Threaded* run emulator and plant threads: one ctest entry, labelled for the
# TSan pass (gtest_discover_tests in CMake 3.25 flattens a LABELS list).
add_test(NAME tendril_core_threaded COMMAND tendril_core_tests --gtest_filter=*Threaded*)
set_tests_properties(tendril_core_threaded PROPERTIES LABELS "unit;core;threaded" TIMEOUT 120
  RUN_SERIAL TRUE)

if(NOT TENDRIL_CORE_ONLY)
  file(GLOB TENDRIL_RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cc)
  if(TENDRIL_RENDER_TEST_SOURCES)
    add_executable(tendril_render_tests ${TENDRIL_RENDER_TEST_SOURCES})
    target_link_libraries(tendril_render_tests PRIVATE tendril_app GTest::gtest_main)
    gtest_discover_tests(tendril_render_tests PROPERTIES "LABELS;unit;LABELS;render" DISCOVERY_TIMEOUT 60)
  endif()
  file(GLOB TENDRIL_APP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cc)
  # The worker's tests get their own executable, labelled "threaded" so that they also run
  # under ThreadSanitizer (scripts/test.sh).
  list(FILTER TENDRIL_APP_TEST_SOURCES EXCLUDE REGEX ".*/(worker|gui_e2e)_test\\.cc$")
  add_executable(tendril_worker_tests ${CMAKE_CURRENT_SOURCE_DIR}/app/worker_test.cc)
  target_link_libraries(tendril_worker_tests PRIVATE tendril_worker GTest::gtest_main)
  # Two labels need LABELS twice: gtest_discover_tests flattens "LABELS;unit;threaded" into
  # LABELS unit plus a stray property "threaded" (cmake issue 17812).
  gtest_discover_tests(tendril_worker_tests PROPERTIES "LABELS;unit;LABELS;threaded" DISCOVERY_TIMEOUT 60)
  if(TENDRIL_APP_TEST_SOURCES)
    add_executable(tendril_app_tests ${TENDRIL_APP_TEST_SOURCES})
    target_link_libraries(tendril_app_tests PRIVATE tendril_app GTest::gtest_main)
    target_compile_definitions(tendril_app_tests PRIVATE
      TENDRIL_BINARY="$<TARGET_FILE:tendril>")
    add_dependencies(tendril_app_tests tendril)
    gtest_discover_tests(tendril_app_tests PROPERTIES "LABELS;unit;LABELS;app" DISCOVERY_TIMEOUT 60)
    # The GUI end to end under Xvfb with xdotool: not "unit" (no sanitizer runs of a GL app).
    add_executable(tendril_gui_e2e_tests ${CMAKE_CURRENT_SOURCE_DIR}/app/gui_e2e_test.cc)
    target_link_libraries(tendril_gui_e2e_tests PRIVATE tendril_app GTest::gtest_main)
    target_compile_definitions(tendril_gui_e2e_tests PRIVATE TENDRIL_BINARY="$<TARGET_FILE:tendril>")
    add_dependencies(tendril_gui_e2e_tests tendril)
    gtest_discover_tests(tendril_gui_e2e_tests PROPERTIES "LABELS;e2e;LABELS;app" DISCOVERY_TIMEOUT 60)
  endif()
endif()

if(TENDRIL_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB TENDRIL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  add_executable(tendril_benchmarks ${TENDRIL_BENCH_SOURCES})
  target_link_libraries(tendril_benchmarks PRIVATE tendril_core benchmark::benchmark)
endif()

# libFuzzer targets (clang only): scripts/fuzz.sh.
option(TENDRIL_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
if(TENDRIL_FUZZ)
  add_subdirectory(fuzz)
endif()
