cmake_minimum_required(VERSION 3.20)
project(tendril VERSION 0.1.0 LANGUAGES C CXX)

# Release by default; Debian-package dependencies only (docs/ARCHITECTURE.md, Dependencies).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TENDRIL_WERROR "Treat warnings as errors" OFF)
option(TENDRIL_CORE_ONLY "Build only tendril_core and its tests (no GL needed)" OFF)
option(TENDRIL_BENCHMARKS "Build the Google Benchmark suite" ON)
option(TENDRIL_PYTHON "Build the tendril Python module into <build>/python (docs/PYTHON.md)" ON)
set(TENDRIL_SANITIZE "" CACHE STRING "Sanitizers: '', 'address,undefined' or 'thread'")
# A sanitizer build's RelWithDebInfo compiles at -O1 with line tables only (-g1): stack traces
# keep function, file and line, and the objects build in about 60 % of the CPU time of -O2 -g
# (docs/ARCHITECTURE.md, Test stages). Set it to "-O2 -g" to debug a report with variables.
set(TENDRIL_SANITIZE_OPT "-O1 -g1" CACHE STRING
  "Optimisation and debug flags of a sanitizer build's RelWithDebInfo configuration")
if(TENDRIL_SANITIZE)
  set(CMAKE_C_FLAGS_RELWITHDEBINFO "${TENDRIL_SANITIZE_OPT} -DNDEBUG")
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "${TENDRIL_SANITIZE_OPT} -DNDEBUG")
endif()

add_compile_options(-Wall -Wextra)
if(TENDRIL_WERROR)
  add_compile_options(-Werror)
endif()
if(TENDRIL_SANITIZE)
  add_compile_options(-fsanitize=${TENDRIL_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # GCC 12's -Wmaybe-uninitialized sees through the sanitizers' instrumentation into libstdc++
  # (std::regex's NFA states, std::function) and reports what cannot happen; the Release build
  # keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=${TENDRIL_SANITIZE})
endif()

# The version recordings carry. Where shipped config/ and assets/ are found (TENDRIL_SOURCE_DIR)
# is defined only on the files that need it (tendril_source_dir()), so that the checkout's path
# is not part of every object's compile line and a second checkout reuses compiler caches.
add_compile_definitions(TENDRIL_VERSION="${PROJECT_VERSION}")
function(tendril_source_dir)
  set_property(SOURCE ${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} APPEND PROPERTY
    COMPILE_DEFINITIONS TENDRIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)

# One folder, one library; a library links only the layers below it (docs/ARCHITECTURE.md,
# Layers). tendril_layer() records each one's folder and direct dependencies for the structure
# check (tests/structure_test.py), which refuses an #include of a folder that is not linked.
set(TENDRIL_LAYERS_FILE ${CMAKE_BINARY_DIR}/layers.txt)
file(WRITE ${TENDRIL_LAYERS_FILE} "")
function(tendril_layer name kind)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS;EXTERNAL" ${ARGN})
  if(NOT L_SOURCES)
    file(GLOB L_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  endif()
  add_library(${name} ${kind} ${L_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${L_DEPS} ${L_EXTERNAL})
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  string(REPLACE ";" " " deps "${L_DEPS}")
  file(APPEND ${TENDRIL_LAYERS_FILE} "${name} ${folder} : ${deps}\n")
endfunction()

# The Python module and its tests use Debian's interpreter (python3-numpy, python3-distributed and
# python3-pytest are installed for it), not whichever python3 comes first on PATH.
if(TENDRIL_PYTHON AND NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python of the module and its tests")
endif()

add_subdirectory(core)
add_subdirectory(devices)
if(TENDRIL_PYTHON)
  add_subdirectory(python)
endif()
if(NOT TENDRIL_CORE_ONLY)
  add_subdirectory(render)
  add_subdirectory(platform)
  add_subdirectory(app)
endif()
add_subdirectory(tests)
