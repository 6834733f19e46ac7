parallax_add_module(NAME trajectory SOURCES
  bspline.cpp
  controller.cpp
  safety_monitor.cpp
  trajectory.cpp
  trajectory_check.cpp
  trajectory_optimizer.cpp
  yaw_aware_astar.cpp
  yaw_lattice.cpp
)
target_link_libraries(parallax_trajectory PUBLIC parallax::map PRIVATE NLopt::nlopt)
