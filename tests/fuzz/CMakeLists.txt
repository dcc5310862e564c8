# libFuzzer targets for the device parsers and the robot loader . Clang only:
#   CC=clang CXX=clang++ cmake -S . -B build/fuzz -DTENDRIL_FUZZ=ON -DTENDRIL_CORE_ONLY=ON \
#     -DTENDRIL_SANITIZE=address,undefined -DTENDRIL_BENCHMARKS=OFF
# scripts/fuzz.sh does this and runs each target for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TENDRIL_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++")
endif()
# Coverage feedback from the code under test too.
foreach(lib tendril_base tendril_model tendril_devices)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
foreach(name ndi msv2 robot_yaml)
  add_executable(fuzz_${name} fuzz_${name}.cc)
  target_link_libraries(fuzz_${name} PRIVATE tendril_devices)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
