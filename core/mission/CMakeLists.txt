parallax_add_module(NAME mission SOURCES
  lockstep_executor.cpp
  threaded_executor.cpp
)
target_link_libraries(parallax_mission PUBLIC parallax::common)
