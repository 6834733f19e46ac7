parallax_add_module(NAME planning SOURCES
  dormant_look.cpp
  exploration_planner.cpp
  frontier_bookkeeping.cpp
  way_home.cpp
)
target_link_libraries(parallax_planning PUBLIC parallax::exploration parallax::trajectory)
