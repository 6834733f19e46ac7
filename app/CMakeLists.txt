find_package(CLI11 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json REQUIRED)

# Command implementations live in a library so tests can call them in-process.
add_library(parallax_app_commands STATIC
  app_context.cpp
  cmd_experiments.cpp
  cmd_export.cpp
  cmd_fly.cpp
  cmd_frontiers.cpp
  scripted_flight.cpp
  cmd_make_scenes.cpp
  cmd_render.cpp
  cmd_pair.cpp
  cmd_run.cpp
  sim_mission.cpp
  colmap_export.cpp
  log_messages.cpp
  recorded_mission.cpp
  frontier_report.cpp
  trajectory_io.cpp
)
target_include_directories(parallax_app_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(parallax_app_commands SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(parallax_app_commands PRIVATE
  PARALLAX_SOURCE_RESOURCE_DIR="${PARALLAX_SOURCE_RESOURCE_DIR}")
target_link_libraries(parallax_app_commands
  PUBLIC CLI11::CLI11 parallax::common parallax::mission parallax::fleet parallax::sim parallax::exploration parallax::perception parallax::recording parallax::record ${OpenCV_LIBS}
         nlohmann_json::nlohmann_json
  PRIVATE parallax::warnings)

add_executable(parallax main.cpp)
target_link_libraries(parallax PRIVATE parallax_app_commands parallax::warnings)
install(TARGETS parallax RUNTIME DESTINATION bin)
install(DIRECTORY ${PARALLAX_SOURCE_RESOURCE_DIR}/ DESTINATION share/parallax/resources)
