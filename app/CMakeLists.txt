# The `tendril` executable, one library per part (docs/ARCHITECTURE.md, Layers): plant factory,
# planner worker thread, the network interface, scene building, headless frames, the GUI, the replay window, the CLI.
find_package(CLI11 REQUIRED)
add_subdirectory(plant)
add_subdirectory(worker)
add_subdirectory(interface)
add_subdirectory(scene)
add_subdirectory(headless)
add_subdirectory(gui)
add_subdirectory(replay)
add_subdirectory(cli)
