find_package(yaml-cpp REQUIRED)

parallax_add_module(NAME common SOURCES
  allocator.cpp
  clock.cpp
  log.cpp
  random.cpp
  yaml_params.cpp
)
target_link_libraries(parallax_common PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
