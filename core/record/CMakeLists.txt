find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json REQUIRED)

# A mission's records, for any Mission (the simulator's or a relay's): its log (MCAP), the
# recorder that writes it, the summary (JSON: the summary is JSON by definition, so the library
# is part of this module's interface) and the output files, with the image and trajectory
# formats they use.
parallax_add_module(NAME record SOURCES
  depth_tap.cpp
  image_io.cpp
  mission_log.cpp
  mission_outputs.cpp
  mission_recorder.cpp
  mission_summary.cpp
  trajectory_files.cpp
)
target_include_directories(parallax_record SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(parallax_record PUBLIC parallax::mission parallax::recording parallax::eval parallax::perception
                      nlohmann_json::nlohmann_json PRIVATE ${OpenCV_LIBS})
