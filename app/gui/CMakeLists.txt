# The desktop application: the main window, the mission worker thread and `parallax gui`.
set(CMAKE_AUTOMOC ON)
add_library(parallax_gui STATIC main_window.cpp mission_worker.cpp gui_command.cpp)
target_include_directories(parallax_gui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parallax_gui PUBLIC parallax_app_commands parallax::widgets PRIVATE parallax::warnings)
