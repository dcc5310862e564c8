# gtest suites mirror the source folders. Labels: unit (all but the Xvfb suite; also run under
# ASan/UBSan), threaded (also run under TSan), e2e (the GUI under Xvfb).
file(GLOB TENDRIL_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cc)
add_executable(tendril_core_tests ${TENDRIL_CORE_TEST_SOURCES})
target_link_libraries(tendril_core_tests PRIVATE tendril_record tendril_geometry tendril_guide
                      tendril_estimate tendril_teleop tendril_alloc_counter GTest::gtest_main)
tendril_source_dir(core/keys_doc_test.cc)  # reads docs/KEYS.md
tendril_source_dir(core/events_test.cc)
tendril_source_dir(core/recording_blocks_test.cc)  # reads a checked-in version 2 file
gtest_discover_tests(tendril_core_tests PROPERTIES "LABELS;unit;LABELS;core" DISCOVERY_TIMEOUT 60)

# Calibration (docs/CALIBRATION.md): the routing maps, the Ceres fit on synthetic data, bad data.
file(GLOB TENDRIL_CALIBRATE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/calibrate/*.cc)
add_executable(tendril_calibrate_tests ${TENDRIL_CALIBRATE_TEST_SOURCES})
target_link_libraries(tendril_calibrate_tests PRIVATE tendril_calibrate tendril_alloc_counter
                      GTest::gtest_main)
gtest_discover_tests(tendril_calibrate_tests PROPERTIES "LABELS;unit;LABELS;core"
  DISCOVERY_TIMEOUT 60)

# Devices: protocol bytes, and (suites named *Threaded*) the clients against the emulators on
# pseudo-terminals with their threads: one ctest entry, serial, labelled for the TSan pass
# (gtest_discover_tests in CMake 3.25 flattens a LABELS list).
file(GLOB TENDRIL_DEVICES_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/devices/*.cc)
add_executable(tendril_devices_tests ${TENDRIL_DEVICES_TEST_SOURCES})
target_link_libraries(tendril_devices_tests PRIVATE tendril_emulator tendril_input tendril_alloc_counter
                      GTest::gtest_main)
gtest_discover_tests(tendril_devices_tests TEST_FILTER "-*Threaded*"
  PROPERTIES "LABELS;unit;LABELS;devices" DISCOVERY_TIMEOUT 60)
add_test(NAME tendril_devices_threaded COMMAND tendril_devices_tests --gtest_filter=*Threaded*)
set_tests_properties(tendril_devices_threaded PROPERTIES LABELS "unit;devices;threaded"
  TIMEOUT 120 RUN_SERIAL TRUE)

# The dependency direction of the layers: every #include names a folder that its target links.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(TENDRIL_STRUCTURE_UNBUILT)
if(NOT TENDRIL_PYTHON)
  set(TENDRIL_STRUCTURE_UNBUILT --unbuilt python)
endif()
add_test(NAME tendril_structure COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/structure_test.py ${PROJECT_SOURCE_DIR} ${TENDRIL_LAYERS_FILE}
  ${TENDRIL_STRUCTURE_UNBUILT})
set_tests_properties(tendril_structure PROPERTIES LABELS "unit;structure")
# Every relative link and anchor of README.md and docs/*.md resolves.
add_test(NAME tendril_docs_links COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/docs_links_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(tendril_docs_links PROPERTIES LABELS "unit;structure")

if(NOT TENDRIL_CORE_ONLY)
  file(GLOB TENDRIL_RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cc)
  add_executable(tendril_render_tests ${TENDRIL_RENDER_TEST_SOURCES})
  tendril_source_dir(render/renderer_test.cc)
  target_link_libraries(tendril_render_tests PRIVATE tendril_headless GTest::gtest_main)
  gtest_discover_tests(tendril_render_tests PROPERTIES "LABELS;unit;LABELS;render" DISCOVERY_TIMEOUT 60)

  # The worker's tests get their own executable, labelled "threaded" so that they also run
  # under ThreadSanitizer (scripts/test.sh). Two labels need LABELS twice: gtest_discover_tests
  # flattens "LABELS;unit;threaded" into LABELS unit plus a stray property "threaded".
  add_executable(tendril_worker_tests ${CMAKE_CURRENT_SOURCE_DIR}/app/worker_test.cc
                 ${CMAKE_CURRENT_SOURCE_DIR}/app/worker_recording_test.cc)
  target_link_libraries(tendril_worker_tests PRIVATE tendril_worker tendril_alloc_counter
                        GTest::gtest_main)
  gtest_discover_tests(tendril_worker_tests PROPERTIES "LABELS;unit;LABELS;threaded" DISCOVERY_TIMEOUT 60)

  file(GLOB TENDRIL_APP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cc)
  list(FILTER TENDRIL_APP_TEST_SOURCES EXCLUDE REGEX ".*/worker(_recording)?_test\\.cc$")
  add_executable(tendril_app_tests ${TENDRIL_APP_TEST_SOURCES})
  target_link_libraries(tendril_app_tests PRIVATE tendril_replay tendril_interface GTest::gtest_main)
  gtest_discover_tests(tendril_app_tests PROPERTIES "LABELS;unit;LABELS;app" DISCOVERY_TIMEOUT 60)

  # The tendril executable as a user runs it: subcommands, files, exit codes.
  file(GLOB TENDRIL_CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.cc)
  list(FILTER TENDRIL_CLI_TEST_SOURCES EXCLUDE REGEX
       ".*/(gui|gui_layout|gui_record_again|gui_replay_drag|teleop|interface_gui)_e2e_test\\.cc$")
  add_executable(tendril_cli_tests ${TENDRIL_CLI_TEST_SOURCES})
  find_package(cppzmq REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(tendril_cli_tests PRIVATE tendril_platform tendril_record tendril_calibrate cppzmq
                        nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(tendril_cli_tests PRIVATE TENDRIL_BINARY="$<TARGET_FILE:tendril>")
  add_dependencies(tendril_cli_tests tendril)
  gtest_discover_tests(tendril_cli_tests PROPERTIES "LABELS;unit;LABELS;app" DISCOVERY_TIMEOUT 60)

  # The GUI end to end under Xvfb with xdotool: not "unit" (no sanitizer runs of a GL app).
  add_executable(tendril_gui_e2e_tests ${CMAKE_CURRENT_SOURCE_DIR}/e2e/gui_e2e_test.cc
                 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/teleop_e2e_test.cc
                 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/gui_layout_e2e_test.cc
                 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/gui_record_again_e2e_test.cc
                 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/gui_replay_drag_e2e_test.cc
                 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/interface_gui_e2e_test.cc)
  target_link_libraries(tendril_gui_e2e_tests PRIVATE tendril_gui tendril_emulator cppzmq
                        nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(tendril_gui_e2e_tests PRIVATE TENDRIL_BINARY="$<TARGET_FILE:tendril>")
  add_dependencies(tendril_gui_e2e_tests tendril)
  # Serial: each picks a free X display by looking for its socket, which two at once can race for.
  gtest_discover_tests(tendril_gui_e2e_tests PROPERTIES "LABELS;e2e;LABELS;app" RUN_SERIAL TRUE
    DISCOVERY_TIMEOUT 60)
endif()

# The Python module's pytest suite (tests/python, docs/PYTHON.md): against the tendril executable.
# Label "python", not "unit": scripts/test.sh runs it as a stage of its own.
if(TENDRIL_PYTHON AND NOT TENDRIL_CORE_ONLY)
  add_test(NAME tendril_python COMMAND ${Python3_EXECUTABLE} -m pytest -p no:cacheprovider -q
           ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(tendril_python PROPERTIES LABELS "python" TIMEOUT 1800
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:tendril_python>;TENDRIL_BIN=$<TARGET_FILE:tendril>")
endif()

if(TENDRIL_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB TENDRIL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  add_executable(tendril_benchmarks ${TENDRIL_BENCH_SOURCES})
  # FCL only as the reference the geometry benchmark compares with (docs/ARCHITECTURE.md,
  # Distances).
  find_package(fcl REQUIRED)
  target_link_libraries(tendril_benchmarks PRIVATE tendril_estimate tendril_geometry fcl
                        benchmark::benchmark)
endif()

# libFuzzer targets (clang only): scripts/fuzz.sh.
option(TENDRIL_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
if(TENDRIL_FUZZ)
  add_subdirectory(fuzz)
endif()
