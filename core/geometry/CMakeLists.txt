parallax_add_module(NAME geometry SOURCES
  camera_model.cpp
)
target_link_libraries(parallax_geometry PUBLIC parallax::common)
