# Scenario files (docs/CONVENTIONS.md, Scenario and robot files) and the live world; obstacle
# meshes are read through assimp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TENDRIL_WORLD_ASSIMP REQUIRED IMPORTED_TARGET assimp)
tendril_layer(tendril_world STATIC DEPS tendril_planner tendril_geometry)
target_link_libraries(tendril_world PRIVATE PkgConfig::TENDRIL_WORLD_ASSIMP)
