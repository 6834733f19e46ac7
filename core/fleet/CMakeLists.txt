parallax_add_module(NAME fleet SOURCES
  base_node.cpp
  cell_assignment.cpp
  cell_problem.cpp
  distributed_fleet.cpp
)
target_link_libraries(parallax_fleet PUBLIC parallax::common parallax::exploration parallax::planning parallax::perception parallax::trajectory)
