# The subcommands and the `tendril` executable (docs/CONVENTIONS.md, Command line). The binary
# stays at build/<config>/app/tendril.
file(GLOB TENDRIL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER TENDRIL_CLI_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
tendril_layer(tendril_cli STATIC SOURCES ${TENDRIL_CLI_SOURCES}
              DEPS tendril_replay tendril_worker tendril_interface tendril_headless tendril_calibrate tendril_alloc_counter EXTERNAL CLI11::CLI11)
# tendril_alloc_counter's objects (the counting operator new) are archived into tendril_cli.
add_executable(tendril main.cc)
target_link_libraries(tendril PRIVATE tendril_cli)
set_target_properties(tendril PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/app)
