# The maths and the single-threaded loop: no GL, no devices, no threads of its own
# (docs/ARCHITECTURE.md, Layers). Each folder is one library; each links only those above it here.
add_subdirectory(base)
add_subdirectory(alloc)
add_subdirectory(model)
add_subdirectory(teleop)
add_subdirectory(geometry)
add_subdirectory(planner)
add_subdirectory(world)
add_subdirectory(guide)
add_subdirectory(loop)
add_subdirectory(estimate)
add_subdirectory(record)
add_subdirectory(calibrate)
