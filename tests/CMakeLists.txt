find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per module, mirroring the source tree.
function(parallax_add_tests NAME)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${NAME} ${T_SOURCES})
  target_link_libraries(${NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main parallax::warnings)
  target_include_directories(${NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${NAME} PRIVATE
    PARALLAX_TEST_RESOURCE_DIR="${PARALLAX_SOURCE_RESOURCE_DIR}")
  gtest_discover_tests(${NAME} PROPERTIES LABELS unit TIMEOUT 60 DISCOVERY_TIMEOUT 30)
endfunction()

parallax_add_tests(parallax_common_tests
  SOURCES core/common/params_test.cpp core/common/clock_test.cpp
  LIBS parallax::common)
parallax_add_tests(parallax_recording_tests
  SOURCES core/recording/mcap_test.cpp core/recording/base64_test.cpp
  LIBS parallax::recording)
# The writer against an independent reader: Foxglove's @mcap/core (from the npm registry,
# versions locked in core/recording/mcap_js/package-lock.json) reads a sample log.
add_executable(parallax_mcap_sample core/recording/mcap_sample.cpp)
target_link_libraries(parallax_mcap_sample PRIVATE parallax::recording parallax::warnings)
find_program(PARALLAX_NODE node)
find_program(PARALLAX_NPM npm)
set(mcap_js_dir ${CMAKE_CURRENT_BINARY_DIR}/mcap_js)
if(PARALLAX_NODE AND PARALLAX_NPM)
  foreach(f package.json package-lock.json read_mcap.mjs)
    configure_file(core/recording/mcap_js/${f} ${mcap_js_dir}/${f} COPYONLY)
  endforeach()
  add_test(NAME recording.mcap_js_install COMMAND ${PARALLAX_NPM} ci --no-audit --no-fund --prefix ${mcap_js_dir})
  set_tests_properties(recording.mcap_js_install PROPERTIES FIXTURES_SETUP mcap_js LABELS integration TIMEOUT 240)
  add_test(NAME recording.sample_log_reads_in_mcap_core
           COMMAND ${CMAKE_COMMAND} -DNODE=${PARALLAX_NODE} -DSAMPLE=$<TARGET_FILE:parallax_mcap_sample>
                   -DREADER=${mcap_js_dir}/read_mcap.mjs -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mcap_sample.mcap
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/core/recording/mcap_js_test.cmake)
  set_tests_properties(recording.sample_log_reads_in_mcap_core PROPERTIES FIXTURES_REQUIRED mcap_js LABELS integration TIMEOUT 120)
  # COLMAP (a Debian package, scripts/setup) reads the exported model of the pairs.
  find_program(PARALLAX_COLMAP colmap)
  if(NOT PARALLAX_COLMAP)
    set(PARALLAX_COLMAP none)
  endif()
  add_test(NAME cli.mission_log
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/mission_log_test.sh $<TARGET_FILE:parallax> ${PARALLAX_NODE}
                   ${mcap_js_dir}/read_mcap.mjs ${CMAKE_CURRENT_BINARY_DIR}/mission_log_out ${PARALLAX_COLMAP})
  set_tests_properties(cli.mission_log PROPERTIES FIXTURES_REQUIRED mcap_js LABELS integration TIMEOUT 240)
else()
  add_test(NAME recording.sample_log_reads_in_mcap_core
           COMMAND ${CMAKE_COMMAND} -E echo "node and npm are needed for the MCAP reader check: run scripts/setup")
  set_tests_properties(recording.sample_log_reads_in_mcap_core PROPERTIES WILL_FAIL TRUE LABELS integration)
endif()
parallax_add_tests(parallax_geometry_tests
  SOURCES core/geometry/camera_model_test.cpp
  LIBS parallax::geometry)
parallax_add_tests(parallax_record_tests
  SOURCES core/record/mission_recorder_test.cpp
  LIBS parallax::record parallax::sim)
parallax_add_tests(parallax_mission_tests
  SOURCES core/mission/executor_test.cpp core/mission/pose_error_margin_test.cpp
          core/mission/look_around_test.cpp core/mission/flown_pair_test.cpp core/mission/flight_test.cpp
          core/mission/tracking_recovery_test.cpp core/mission/exploration_end_test.cpp
          core/mission/look_around_flight_test.cpp core/mission/exploration_agent_test.cpp
          core/mission/depth_requests_test.cpp core/mission/mission_test.cpp
          core/mission/link_intake_test.cpp core/mission/agent_fleet_member_test.cpp core/mission/agent_mapping_test.cpp
          core/mission/pair_visit_test.cpp core/mission/recovery_flights_test.cpp core/mission/return_flight_test.cpp
          core/mission/target_planning_test.cpp
  LIBS parallax::mission parallax::sim)
parallax_add_tests(parallax_sim_tests
  SOURCES drivers/sim/scene_test.cpp drivers/sim/renderer_test.cpp drivers/sim/texture_test.cpp
          drivers/sim/drone_model_test.cpp drivers/sim/sim_world_test.cpp drivers/sim/random_scenes_test.cpp
  LIBS parallax::sim)
# Every implementation of an interface held to its contract (typed tests).
parallax_add_tests(parallax_conformance_tests
  SOURCES conformance/depth_estimator_conformance_test.cpp conformance/odometry_conformance_test.cpp
          conformance/vehicle_link_conformance_test.cpp
  LIBS parallax_app_commands)
parallax_add_tests(parallax_app_tests
  SOURCES app/colmap_export_test.cpp app/config_files_test.cpp app/sim_mission_test.cpp
  LIBS parallax_app_commands)

# The command-line contract, through the real executable.
add_test(NAME cli.help COMMAND parallax --help)
add_test(NAME cli.unknown_option_exits_2 COMMAND parallax fly --bogus)
set_tests_properties(cli.unknown_option_exits_2 PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.exit_codes COMMAND ${CMAKE_COMMAND} -DPARALLAX=$<TARGET_FILE:parallax> -DPARALLAX_GUI=${PARALLAX_BUILD_GUI}
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_out -P ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_test.cmake)
set_tests_properties(cli.help cli.unknown_option_exits_2 cli.exit_codes PROPERTIES LABELS integration TIMEOUT 120)

# Architecture rules: core/ has no Qt, and nobody includes another module's internal/ headers.
add_test(NAME architecture.layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture_test.cmake)
set_tests_properties(architecture.layering PROPERTIES LABELS unit)

if(PARALLAX_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

parallax_add_tests(parallax_eval_tests
  SOURCES core/eval/metrics_test.cpp
  LIBS parallax::eval)
parallax_add_tests(parallax_map_tests
  SOURCES core/map/map_test.cpp core/map/depth_alignment_test.cpp core/map/unknown_blocks_test.cpp
  LIBS parallax::map parallax::sim)
parallax_add_tests(parallax_exploration_tests
  SOURCES core/exploration/reconstructability_test.cpp core/exploration/frontier_structure_test.cpp
          core/exploration/exploration_map_test.cpp
          core/exploration/global_tour_test.cpp core/exploration/local_refinement_test.cpp
          core/exploration/visited_places_test.cpp core/exploration/map_writer_test.cpp
  LIBS parallax::exploration parallax::sim)
parallax_add_tests(parallax_perception_tests
  SOURCES core/perception/pair_depth_estimator_test.cpp core/perception/depth_worker_pool_test.cpp
    core/perception/visual_inertial_odometry_test.cpp core/perception/feature_tracker_test.cpp
    core/perception/map_anchored_odometry_test.cpp core/perception/dji_readings_test.cpp
  LIBS parallax::perception parallax::sim)

parallax_add_tests(parallax_planning_tests
  SOURCES core/planning/exploration_planner_test.cpp core/planning/frontier_bookkeeping_test.cpp core/planning/dormant_look_test.cpp
          core/planning/way_home_test.cpp
  LIBS parallax::planning parallax::sim)
parallax_add_tests(parallax_trajectory_tests
  SOURCES core/trajectory/yaw_aware_astar_test.cpp core/trajectory/yaw_lattice_test.cpp core/trajectory/controller_test.cpp
          core/trajectory/paged_array_test.cpp core/trajectory/safety_monitor_test.cpp
          core/trajectory/trajectory_optimizer_test.cpp core/trajectory/closed_loop_tracking_test.cpp
  LIBS parallax::trajectory parallax::sim)

# GUI: QtTest under Xvfb with the xcb platform and Mesa's software renderer (QOpenGLWidget
# cannot run on the offscreen platform).
if(PARALLAX_BUILD_GUI)
  find_package(Qt6 REQUIRED COMPONENTS Test)
  set(CMAKE_AUTOMOC ON)
  add_executable(parallax_gui_tests app/gui/gui_test.cpp)
  target_link_libraries(parallax_gui_tests PRIVATE parallax_gui Qt6::Test parallax::warnings)
  target_include_directories(parallax_gui_tests PRIVATE ${PROJECT_SOURCE_DIR})
  parallax_add_tests(parallax_widgets_tests
    SOURCES widgets/voxel_instances_test.cpp
    LIBS parallax::widgets)
  find_program(XVFB_RUN xvfb-run REQUIRED)
  add_test(NAME gui.main_window COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:parallax_gui_tests>)
  set_tests_properties(gui.main_window PROPERTIES LABELS integration TIMEOUT 180
                       ENVIRONMENT "QT_QPA_PLATFORM=xcb;LIBGL_ALWAYS_SOFTWARE=1;XDG_RUNTIME_DIR=${CMAKE_CURRENT_BINARY_DIR}")
endif()
parallax_add_tests(parallax_fleet_tests
  SOURCES core/fleet/cell_assignment_test.cpp core/fleet/base_node_test.cpp
  LIBS parallax::fleet parallax::sim)
