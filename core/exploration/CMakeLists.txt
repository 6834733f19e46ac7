parallax_add_module(NAME exploration SOURCES frontier_structure.cpp reconstructability.cpp pair_sampler.cpp)
target_link_libraries(parallax_exploration PUBLIC parallax::map)
