# libFuzzer targets for the device parsers, the robot and scenario loaders, the recording reader,
# the point readers, the mesh loading path and the interface's commands. Clang only:
#   CC=clang CXX=clang++ cmake -S . -B build/fuzz -DTENDRIL_FUZZ=ON -DTENDRIL_CORE_ONLY=ON \
#     -DTENDRIL_SANITIZE=address,undefined -DTENDRIL_BENCHMARKS=OFF
# scripts/fuzz.sh does this and runs each target for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TENDRIL_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++")
endif()
# Coverage feedback from the code under test too.
foreach(lib tendril_base tendril_model tendril_devices tendril_record)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
# The network interface's command parser (app/interface is not built with TENDRIL_CORE_ONLY, so
# the target compiles the parser's one file; it needs only core and nlohmann-json).
find_package(nlohmann_json 3 REQUIRED)
target_compile_options(tendril_world PRIVATE -fsanitize=fuzzer-no-link)
add_executable(fuzz_interface_command fuzz_interface_command.cc
               ${PROJECT_SOURCE_DIR}/app/interface/command_parser.cc)
target_link_libraries(fuzz_interface_command PRIVATE tendril_world nlohmann_json::nlohmann_json)
target_compile_options(fuzz_interface_command PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_interface_command PRIVATE -fsanitize=fuzzer)
foreach(name ndi msv2 robot_yaml scenario_yaml recording points mesh)
  add_executable(fuzz_${name} fuzz_${name}.cc)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
foreach(name ndi msv2 robot_yaml)
  target_link_libraries(fuzz_${name} PRIVATE tendril_devices)
endforeach()
foreach(name scenario_yaml points mesh)
  target_link_libraries(fuzz_${name} PRIVATE tendril_world)
endforeach()
target_link_libraries(fuzz_recording PRIVATE tendril_record)
