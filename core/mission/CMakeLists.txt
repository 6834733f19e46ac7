parallax_add_module(NAME mission SOURCES
  agent_fleet_member.cpp
  agent_mapping.cpp
  agent_params.cpp
  agent_workspace.cpp
  depth_requests.cpp
  exploration_agent.cpp
  exploration_end.cpp
  fleet_log_line.cpp
  flight.cpp
  flown_pair.cpp
  link_intake.cpp
  look_around.cpp
  look_around_flight.cpp
  pair_visit.cpp
  pose_error_margin.cpp
  recovery_flights.cpp
  return_flight.cpp
  target_planning.cpp
  lockstep_executor.cpp
  mission.cpp
  threaded_executor.cpp
  tracking_recovery.cpp
)
target_link_libraries(parallax_mission PUBLIC parallax::common parallax::planning parallax::eval parallax::perception parallax::fleet)
