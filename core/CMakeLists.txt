# Modules in dependency order: each may use only the ones above it.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(map)
add_subdirectory(exploration)
add_subdirectory(trajectory)
add_subdirectory(mission)
