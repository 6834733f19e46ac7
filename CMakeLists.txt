cmake_minimum_required(VERSION 3.25)
project(parallax VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(PARALLAX_BUILD_TESTS "Build the tests" ON)
option(PARALLAX_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(PARALLAX_BUILD_GUI "Build the Qt desktop application" ON)

# Resources are found next to the executable when installed, or in the source tree.
set(PARALLAX_SOURCE_RESOURCE_DIR "${CMAKE_SOURCE_DIR}/resources")

include(cmake/ParallaxWarnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)

add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(app)
if(PARALLAX_BUILD_GUI)
  add_subdirectory(widgets)
  add_subdirectory(app/gui)
  target_link_libraries(parallax PRIVATE parallax_gui)
  target_compile_definitions(parallax PRIVATE PARALLAX_WITH_GUI=1)
endif()

if(PARALLAX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(packaging/CPackConfig.cmake)
