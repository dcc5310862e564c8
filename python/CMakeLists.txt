# The `tendril` Python module (docs/PYTHON.md): the core API bound with pybind11, built into
# <build>/python so that PYTHONPATH=<build>/python finds it, and installed into the system's
# Python path. It sits above every core library and links no GL, device or application code.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# The core libraries go into a shared object: position-independent code (without semantic
# interposition, so their own calls inline as in the executable).
foreach(lib tendril_base tendril_model tendril_geometry tendril_planner tendril_world
            tendril_guide tendril_loop tendril_estimate tendril_record)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()

tendril_layer(tendril_python MODULE DEPS tendril_record tendril_estimate
              EXTERNAL pybind11::module)
pybind11_extension(tendril_python)
set_target_properties(tendril_python PROPERTIES OUTPUT_NAME tendril
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The interpreter's own site folder (Debian: /usr/local/lib/python3.X/dist-packages, on its
# sys.path), or -DTENDRIL_PYTHON_INSTALL_DIR=... for another. The installed module finds the
# shipped config/ through TENDRIL_CONFIG_DIR or the source tree it was built from.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
  OUTPUT_VARIABLE _tendril_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
set(TENDRIL_PYTHON_INSTALL_DIR ${_tendril_platlib} CACHE PATH "Where `install` puts the module")
install(TARGETS tendril_python LIBRARY DESTINATION ${TENDRIL_PYTHON_INSTALL_DIR})
