parallax_add_module(NAME mission SOURCES
  agent_params.cpp
  depth_requests.cpp
  exploration_agent.cpp
  exploration_end.cpp
  fleet_log_line.cpp
  flight.cpp
  flown_pair.cpp
  look_around.cpp
  look_around_flight.cpp
  pose_error_margin.cpp
  lockstep_executor.cpp
  mission.cpp
  threaded_executor.cpp
  tracking_recovery.cpp
)
target_link_libraries(parallax_mission PUBLIC parallax::common parallax::planning parallax::eval parallax::perception parallax::fleet)
