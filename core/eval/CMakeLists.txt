parallax_add_module(NAME eval SOURCES
  metrics.cpp
)
target_link_libraries(parallax_eval PUBLIC parallax::map)
