# Reusable Qt views of a mission: they read immutable MissionSnapshots and emit operator
# requests; they know nothing of how the mission runs (app/gui wires them to a worker).
find_package(Qt6 REQUIRED COMPONENTS Widgets OpenGL OpenGLWidgets Charts)
set(CMAKE_AUTOMOC ON)
add_library(parallax_widgets STATIC map_view.cpp fleet_panel.cpp pair_inspector.cpp chart_panel.cpp voxel_instances.cpp)
add_library(parallax::widgets ALIAS parallax_widgets)
target_include_directories(parallax_widgets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parallax_widgets PUBLIC Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets Qt6::Charts parallax::mission
                      PRIVATE parallax::warnings)
