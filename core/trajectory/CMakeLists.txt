parallax_add_module(NAME trajectory SOURCES
  controller.cpp
  yaw_aware_astar.cpp
)
target_link_libraries(parallax_trajectory PUBLIC parallax::map)
