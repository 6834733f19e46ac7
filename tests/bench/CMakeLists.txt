find_package(benchmark REQUIRED)

add_executable(parallax_sim_bench sim_bench.cpp)
target_link_libraries(parallax_sim_bench PRIVATE parallax::sim parallax::mission benchmark::benchmark parallax::warnings)
target_include_directories(parallax_sim_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(parallax_sim_bench PRIVATE PARALLAX_BENCH_RESOURCE_DIR="${PARALLAX_SOURCE_RESOURCE_DIR}")

add_executable(parallax_map_bench map_bench.cpp)
target_link_libraries(parallax_map_bench PRIVATE parallax::exploration parallax::trajectory parallax::sim benchmark::benchmark parallax::warnings)
target_include_directories(parallax_map_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(parallax_map_bench PRIVATE PARALLAX_BENCH_RESOURCE_DIR="${PARALLAX_SOURCE_RESOURCE_DIR}")

add_executable(parallax_exploration_bench exploration_bench.cpp)
target_link_libraries(parallax_exploration_bench PRIVATE parallax::exploration benchmark::benchmark parallax::warnings)
target_include_directories(parallax_exploration_bench PRIVATE ${PROJECT_SOURCE_DIR})

add_executable(parallax_fleet_bench fleet_bench.cpp)
target_link_libraries(parallax_fleet_bench PRIVATE parallax::fleet benchmark::benchmark parallax::warnings)
target_include_directories(parallax_fleet_bench PRIVATE ${PROJECT_SOURCE_DIR})

add_executable(parallax_perception_bench perception_bench.cpp)
target_link_libraries(parallax_perception_bench PRIVATE parallax::perception parallax::sim benchmark::benchmark parallax::warnings)
target_include_directories(parallax_perception_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(parallax_perception_bench PRIVATE PARALLAX_BENCH_RESOURCE_DIR="${PARALLAX_SOURCE_RESOURCE_DIR}")

add_executable(parallax_replay_bench replay_bench.cpp)
target_link_libraries(parallax_replay_bench PRIVATE parallax_app_commands benchmark::benchmark parallax::warnings)
target_include_directories(parallax_replay_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(parallax_replay_bench PRIVATE PARALLAX_BENCH_RESOURCE_DIR="${PARALLAX_SOURCE_RESOURCE_DIR}")

add_executable(parallax_snapshot_bench snapshot_bench.cpp)
target_link_libraries(parallax_snapshot_bench PRIVATE parallax_app_commands benchmark::benchmark parallax::warnings)
target_include_directories(parallax_snapshot_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(parallax_snapshot_bench PRIVATE PARALLAX_BENCH_RESOURCE_DIR="${PARALLAX_SOURCE_RESOURCE_DIR}")
