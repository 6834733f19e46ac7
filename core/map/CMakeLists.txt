find_package(octomap REQUIRED)

parallax_add_module(NAME map SOURCES
  depth_alignment.cpp
  esdf.cpp
  hgrid.cpp
  occupancy_map.cpp
  octree_mirror.cpp
  point_cloud_ply.cpp
  surface_stamps.cpp
  unknown_blocks.cpp
)
target_link_libraries(parallax_map PUBLIC parallax::geometry PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(parallax_map SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
