# One INTERFACE target carries the warning flags for our own code; third-party headers are
# included as SYSTEM so their warnings do not drown ours.
add_library(parallax_warnings INTERFACE)
add_library(parallax::warnings ALIAS parallax_warnings)
target_compile_options(parallax_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror=return-type)

# A module library: parallax_add_module(NAME map SOURCES a.cpp b.cpp)
# creates parallax_map with alias parallax::map, includes from the repository root.
function(parallax_add_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES" ${ARGN})
  add_library(parallax_${M_NAME} STATIC ${M_SOURCES})
  add_library(parallax::${M_NAME} ALIAS parallax_${M_NAME})
  target_include_directories(parallax_${M_NAME} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(parallax_${M_NAME} PRIVATE parallax::warnings)
  set_target_properties(parallax_${M_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
