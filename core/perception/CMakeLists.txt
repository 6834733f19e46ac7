# Interfaces now; the pair depth estimator and the VIO land here with the perception issue.
add_library(parallax_perception INTERFACE)
add_library(parallax::perception ALIAS parallax_perception)
target_link_libraries(parallax_perception INTERFACE parallax::common)
