# The network interface (docs/INTERFACE.md): a ZeroMQ server thread that validates JSON commands
# and hands them to the planner worker the way the GUI does, and publishes its snapshots as
# states. Above app/worker; the CLI (`tendril serve`) and the GUI (`--listen`) use it.
find_package(cppzmq REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
tendril_layer(tendril_interface STATIC DEPS tendril_worker EXTERNAL cppzmq nlohmann_json::nlohmann_json)
