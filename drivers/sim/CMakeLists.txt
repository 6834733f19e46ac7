find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)

parallax_add_module(NAME sim SOURCES
  drone_model.cpp
  ground_truth.cpp
  mesh_builder.cpp
  oracle_perception.cpp
  procedural_scenes.cpp
  random_scenes.cpp
  renderer.cpp
  scene.cpp
  scene_writer.cpp
  sensor_model.cpp
  sim_world.cpp
  texture.cpp
)
target_link_libraries(parallax_sim PUBLIC parallax::common parallax::geometry parallax::perception parallax::map
                      PRIVATE embree assimp::assimp)
# The per-pixel shading loop is the simulator's hot path (docs/benchmarks.md).
set_source_files_properties(renderer.cpp texture.cpp PROPERTIES COMPILE_OPTIONS "-O3")
