parallax_add_module(NAME exploration SOURCES
  exploration_map.cpp
  frontier_structure.cpp
  global_tour.cpp
  local_refinement.cpp
  map_writer.cpp
  pair_sampler.cpp
  reconstructability.cpp
  visited_places.cpp
)
target_link_libraries(parallax_exploration PUBLIC parallax::map parallax::perception)
