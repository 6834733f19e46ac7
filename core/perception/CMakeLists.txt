find_package(OpenCV REQUIRED COMPONENTS core imgproc video calib3d)
find_package(Ceres REQUIRED)

parallax_add_module(NAME perception SOURCES
  depth_worker_pool.cpp
  dji_readings.cpp
  feature_tracker.cpp
  map_anchored_odometry.cpp
  pair_depth_estimator.cpp
  place_recognition.cpp
  sky_mask.cpp
  visual_inertial_odometry.cpp
)
target_include_directories(parallax_perception SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(parallax_perception PUBLIC parallax::geometry parallax::map parallax::common PRIVATE ${OpenCV_LIBS} Ceres::ceres)
