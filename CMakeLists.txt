cmake_minimum_required(VERSION 3.10)
project(fuzzy_visual_servo)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS
  cv_bridge diagnostic_msgs diagnostic_updater dynamic_reconfigure geometry_msgs image_geometry image_transport
  message_generation nodelet pluginlib rosbag roscpp rosgraph_msgs roslib roslz4 sensor_msgs std_msgs std_srvs tf2_eigen
  tf2_ros visualization_msgs)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
find_package(Bullet REQUIRED)
find_package(urdfdom REQUIRED)
# ViSP's vpServo: the classic IBVS / PBVS baselines of `experiment compare` (issue 12). Its config
# appends -fopenmp, a -std flag and (Debug) coverage flags to CMAKE_CXX_FLAGS; found inside a
# function, those stay in the function's scope, so that nothing but the baselines library sees
# ViSP (clang, for the sanitizers, has no OpenMP here).
function(fvs_find_visp)
  find_package(VISP REQUIRED COMPONENTS visp_core visp_vs visp_visual_features)
  set(VISP_INCLUDE_DIRS "${VISP_INCLUDE_DIRS}" PARENT_SCOPE)
  set(VISP_LIBRARIES "${VISP_LIBRARIES}" PARENT_SCOPE)
endfunction()
fvs_find_visp()
# yaml-cpp's CMake config names its variables differently across versions; catkin_package's
# DEPENDS wants <NAME>_INCLUDE_DIRS / _LIBRARIES.
set(YAML_CPP_INCLUDE_DIRS ${YAML_CPP_INCLUDE_DIR})


add_message_files(FILES
  CameraMotion.msg
  FeatureTrajectorySample.msg
  IdentificationCommand.msg
  ImageFeatures.msg
  LinearMoveImage.msg
  PoseEstimate.msg
  ReferenceTrajectories.msg
  ReferenceTrajectory.msg
  RigDescription.msg
  ServoState.msg
  SweepView.msg
)
add_service_files(FILES
  LinearMove.srv
  ResetCamera.srv
  SetObjectMotion.srv
)
generate_messages(DEPENDENCIES geometry_msgs sensor_msgs std_msgs)

generate_dynamic_reconfigure_options(
  cfg/FeatureExtractor.cfg
  cfg/FuzzyEstimator.cfg
  cfg/ScaraSim.cfg
  cfg/ServoController.cfg
)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_baselines ${PROJECT_NAME}_ros
  CATKIN_DEPENDS cv_bridge diagnostic_msgs diagnostic_updater dynamic_reconfigure geometry_msgs image_transport
                 message_runtime nodelet rosbag roscpp rosgraph_msgs roslib sensor_msgs std_msgs std_srvs tf2_eigen tf2_ros
                 visualization_msgs
  DEPENDS BULLET EIGEN3 OpenCV YAML_CPP urdfdom
)

set(FVS_WARNINGS -Wall -Wextra -Werror)
# The include path every target shares holds no ROS: the ROS headers are added per target
# (fvs_use_ros), so that the core cannot reach them; cmake/check_ros_free_layer.cmake checks what it
# did include, since Debian installs ROS headers in /usr/include, which every compiler sees.
include_directories(include)
include_directories(SYSTEM ${BULLET_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS}
  ${urdfdom_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIRS})

# A target on the ROS layer: the ROS include path and the ROS library.
function(fvs_use_ros target)
  target_include_directories(${target} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${target} ${PROJECT_NAME}_ros)
  add_dependencies(${target} ${${PROJECT_NAME}_EXPORTED_TARGETS})
endfunction()

# --- ROS-free core: mathematics, simulation, learning ----------------------------------------
add_library(${PROJECT_NAME}_core
  src/common/lens_distortion.cpp
  src/common/plant.cpp
  src/control/law_file.cpp
  src/control/range_inversion.cpp
  src/control/rest_views.cpp
  src/control/servo_controller.cpp
  src/control/servo_motions.cpp
  src/control/servo_parameters.cpp
  src/control/servo_prediction.cpp
  src/control/servo_session.cpp
  src/control/trajectory_sample_recorder.cpp
  src/estimation/calibration.cpp
  src/estimation/fuzzy_pose_estimator.cpp
  src/estimation/sim_calibration.cpp
  src/estimation/square_pnp.cpp
  src/estimation/sweep_views.cpp
  src/experiments/ablation.cpp
  src/experiments/experiment_rig.cpp
  src/experiments/report.cpp
  src/experiments/servo_runner.cpp
  src/experiments/tracking.cpp
  src/experiments/training.cpp
  src/features/feature_extractor.cpp
  src/features/feature_overlay.cpp
  src/features/quad_detector.cpp
  src/features/quad_features.cpp
  src/fuzzy/takagi_sugeno_table.cpp
  src/fuzzy/triangular_partition.cpp
  src/io/camera_record.cpp
  src/io/fll_export.cpp
  src/io/output_path.cpp
  src/io/provenance.cpp
  src/io/rule_table_file.cpp
  src/io/yaml_io.cpp
  src/learning/class_keys.cpp
  src/learning/desired_trajectory.cpp
  src/learning/fmfnn.cpp
  src/learning/fmfnn_file.cpp
  src/learning/fmfnn_trainer.cpp
  src/learning/learning_file_support.cpp
  src/learning/online_learning.cpp
  src/learning/plant_identification.cpp
  src/learning/recording_rig.cpp
  src/learning/retraining.cpp
  src/learning/trajectory_library_file.cpp
  src/sim/bullet_free_camera.cpp
  src/sim/bullet_scara.cpp
  src/sim/camera_faults.cpp
  src/sim/camera_renderer.cpp
  src/sim/linear_move.cpp
  src/sim/live_simulation.cpp
  src/sim/pipeline_sync.cpp
  src/sim/polygon_rasterizer.cpp
  src/sim/scara_model.cpp
  src/sim/scara_simulator.cpp
  src/sim/scenario.cpp
  src/sim/target_object.cpp
)
# Not devel/include either, where the messages and dynamic_reconfigure headers are generated.
get_target_property(fvs_core_includes ${PROJECT_NAME}_core INCLUDE_DIRECTORIES)
list(REMOVE_ITEM fvs_core_includes ${CATKIN_DEVEL_PREFIX}/include)
set_target_properties(${PROJECT_NAME}_core PROPERTIES INCLUDE_DIRECTORIES "${fvs_core_includes}")
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${BULLET_LIBRARIES} ${OpenCV_LIBS} ${urdfdom_LIBRARIES}
  ${YAML_CPP_LIBRARIES})
target_compile_options(${PROJECT_NAME}_core PRIVATE ${FVS_WARNINGS})
# After every build of a ROS-free library (the core here, the baselines below): none of its
# objects included a ROS header (the compiler's dependency files list what each one read). It
# fails closed; -Dfuzzy_visual_servo_SKIP_LAYER_CHECK=ON builds unchecked (cmake/check_ros_free_layer.cmake).
option(${PROJECT_NAME}_SKIP_LAYER_CHECK "Build the ROS-free libraries without checking that they include no ROS header" OFF)
set(FVS_ROS_PACKAGES ${catkin_FIND_COMPONENTS} ros rosconsole roscpp_serialization roscpp_traits rostime
  xmlrpcpp rosbag_storage class_loader message_filters tf2 tf2_msgs actionlib actionlib_msgs)
function(fvs_check_ros_free target)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DNAME=${target} -DOBJECT_DIR=${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/${target}.dir
      "-DROS_PACKAGES=${FVS_ROS_PACKAGES}" -DPACKAGE_INCLUDE=${PROJECT_SOURCE_DIR}/include/${PROJECT_NAME}
      -DDEVEL_INCLUDE=${CATKIN_DEVEL_PREFIX}/include -DLIBRARY=$<TARGET_FILE:${target}> -DSKIP=${${PROJECT_NAME}_SKIP_LAYER_CHECK}
      -P ${PROJECT_SOURCE_DIR}/cmake/check_ros_free_layer.cmake
    VERBATIM)
endfunction()
fvs_check_ros_free(${PROJECT_NAME}_core)

# --- ROS-free baselines: ViSP's servos fed from the same pipeline, and the experiments that ---
# --- set them beside the fuzzy laws (`experiment compare`, `benchmark`, `plants`) -------------
add_library(${PROJECT_NAME}_baselines
  src/baselines/benchmark.cpp
  src/baselines/comparison.cpp
  src/baselines/plant_grid.cpp
  src/baselines/visp_baseline.cpp
)
target_include_directories(${PROJECT_NAME}_baselines SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_baselines PUBLIC ${PROJECT_NAME}_core PRIVATE ${VISP_LIBRARIES})
target_compile_options(${PROJECT_NAME}_baselines PRIVATE ${FVS_WARNINGS})
fvs_check_ros_free(${PROJECT_NAME}_baselines)

# --- ROS glue: message conversions, bags, the ROS objects the nodelets are --------------------
add_library(${PROJECT_NAME}_ros
  src/ros/bag_framing.cpp
  src/ros/bag_io.cpp
  src/ros/bag_writer.cpp
  src/ros/calibration_bag.cpp
  src/ros/camera_input.cpp
  src/ros/command_input.cpp
  src/ros/experiment_bag.cpp
  src/ros/image_lockstep.cpp
  src/ros/message_conversions.cpp
  src/ros/nodelet_diagnostics.cpp
  src/ros/rig_description.cpp
  src/ros/ros_feature_extractor.cpp
  src/ros/ros_fuzzy_estimator.cpp
  src/ros/ros_scara_sim.cpp
  src/ros/ros_scara_sim_services.cpp
  src/ros/ros_servo_controller.cpp
  src/ros/ros_servo_markers.cpp
  src/ros/ros_servo_runner.cpp
  src/ros/sim_state_publisher.cpp
)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
# bag_framing decompresses a bag's bz2 and lz4 chunks (roslz4 is in catkin_LIBRARIES) to check their
# records before rosbag reads them.
find_package(BZip2 REQUIRED)
target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME}_core ${catkin_LIBRARIES} PRIVATE BZip2::BZip2)
target_compile_options(${PROJECT_NAME}_ros PRIVATE ${FVS_WARNINGS})
add_dependencies(${PROJECT_NAME}_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

# The two libraries of many sources compile as unity builds (CMake >= 3.16 batches 8 sources
# into one translation unit): the heavy headers (OpenCV, Eigen, Bullet, roscpp) are parsed once
# per batch, not once per source, which cut a batch of the core from 43 s to 15 s of compiler
# time. So a source's file-local helpers must not share a name with another's (shared ones live
# in src/*/..._conversions.h, value_errors.h, report_support.h). GCC's -Wsubobject-linkage
# treats every source of a batch as a header; the types it warns about are file-local on purpose.
set_target_properties(${PROJECT_NAME}_core ${PROJECT_NAME}_ros PROPERTIES UNITY_BUILD ON)
foreach(fvs_unity_target ${PROJECT_NAME}_core ${PROJECT_NAME}_ros)
  target_compile_options(${fvs_unity_target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
endforeach()

# --- the plugin library: registers the nodelets, nothing else --------------------------------
add_library(${PROJECT_NAME}_nodelets src/nodelets/nodelets.cpp)
fvs_use_ros(${PROJECT_NAME}_nodelets)
target_compile_options(${PROJECT_NAME}_nodelets PRIVATE ${FVS_WARNINGS})

# --- command-line tools: on the ROS library (package paths, bags), never on the plugins -------
foreach(tool calibrate demo_supervisor estimator_accuracy extract_features feature_demo pipeline_latency retrain
             sweep_driver use_sim_time_guard)
  add_executable(${tool} src/tools/${tool}.cpp)
endforeach()
# experiment: one source per group of subcommands over shared option parsing and outputs.
add_executable(experiment src/tools/experiment/benchmarks.cpp src/tools/experiment/common.cpp
  src/tools/experiment/main.cpp src/tools/experiment/servo.cpp src/tools/experiment/train.cpp)
target_link_libraries(experiment ${PROJECT_NAME}_baselines)
foreach(tool calibrate demo_supervisor estimator_accuracy experiment extract_features feature_demo pipeline_latency retrain
             sweep_driver use_sim_time_guard)
  fvs_use_ros(${tool})
  target_compile_options(${tool} PRIVATE ${FVS_WARNINGS})
endforeach()

# --- install --------------------------------------------------------------------------------
install(TARGETS ${PROJECT_NAME}_baselines ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS calibrate demo_supervisor estimator_accuracy experiment extract_features feature_demo pipeline_latency retrain
  sweep_driver use_sim_time_guard
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
catkin_install_python(PROGRAMS scripts/plot_experiment DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch rviz urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# --- tests: core gtests, then rostests with the nodelets in a manager ------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # A rostest: the gtest `name` built from the sources after `launch`, run by that launch file
  # against the nodelets.
  function(fvs_rostest name launch)
    add_rostest_gtest(${name} ${launch} ${ARGN})
    fvs_use_ros(${name})
    target_compile_options(${name} PRIVATE ${FVS_WARNINGS})
    add_dependencies(${name} ${PROJECT_NAME}_nodelets)
  endfunction()
  catkin_add_gtest(test_features
    test/core/render_support.cpp
    test/core/test_features.cpp)
  target_link_libraries(test_features ${PROJECT_NAME}_core gtest_main)
  target_compile_options(test_features PRIVATE ${FVS_WARNINGS})

  catkin_add_gtest(test_estimation
    test/core/render_support.cpp
    test/core/test_estimation.cpp)
  target_link_libraries(test_estimation ${PROJECT_NAME}_core gtest_main)
  target_compile_options(test_estimation PRIVATE ${FVS_WARNINGS})

  catkin_add_gtest(test_sim
    test/core/test_sim_camera_renderer.cpp
    test/core/test_sim_motion.cpp
    test/core/test_sim_polygon_rasterizer.cpp
    test/core/test_sim_scara_model.cpp
    test/core/test_sim_scara_simulator.cpp
    test/core/test_sim_pipeline_sync.cpp
    test/core/test_sim_live_simulation.cpp
    test/core/test_sim_scenario.cpp)
  target_link_libraries(test_sim ${PROJECT_NAME}_core gtest_main)
  target_compile_definitions(test_sim PRIVATE FVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(test_sim PRIVATE ${FVS_WARNINGS})

  catkin_add_gtest(test_estimation_sim test/core/test_estimation_sim.cpp)
  target_link_libraries(test_estimation_sim ${PROJECT_NAME}_core gtest_main)
  target_compile_definitions(test_estimation_sim PRIVATE FVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CALIBRATE_TOOL="$<TARGET_FILE:calibrate>")
  target_compile_options(test_estimation_sim PRIVATE ${FVS_WARNINGS})
  add_dependencies(test_estimation_sim calibrate)

  # Core tests on the shipped tables and scenario (FVS_SOURCE_DIR, test/support/paper_rig.h).
  foreach(t control camera_faults feature_tracker free_camera plant_identification)
    catkin_add_gtest(test_${t} test/core/test_${t}.cpp)
    target_link_libraries(test_${t} ${PROJECT_NAME}_core gtest_main)
    target_compile_definitions(test_${t} PRIVATE FVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_options(test_${t} PRIVATE ${FVS_WARNINGS})
  endforeach()

  catkin_add_gtest(test_experiments test/core/test_experiments.cpp)
  target_link_libraries(test_experiments ${PROJECT_NAME}_core gtest_main)
  target_compile_definitions(test_experiments PRIVATE FVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EXPERIMENT_TOOL="$<TARGET_FILE:experiment>")
  target_compile_options(test_experiments PRIVATE ${FVS_WARNINGS})
  add_dependencies(test_experiments experiment)

  # On the baselines library (ViSP): `experiment compare`, and `experiment benchmark`'s Wilson
  # intervals, seeded draw and determinism (issue 22).
  foreach(t baselines benchmark)
    catkin_add_gtest(test_${t} test/core/test_${t}.cpp)
    target_link_libraries(test_${t} ${PROJECT_NAME}_baselines gtest_main)
    target_compile_definitions(test_${t} PRIVATE FVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      EXPERIMENT_TOOL="$<TARGET_FILE:experiment>")
    target_compile_options(test_${t} PRIVATE ${FVS_WARNINGS})
    add_dependencies(test_${t} experiment)
  endforeach()

  # The ROS-free libraries' layer check, failing and passing (issue 25).
  catkin_add_gtest(test_layer_check test/core/test_layer_check.cpp)
  target_link_libraries(test_layer_check gtest_main)
  target_compile_definitions(test_layer_check PRIVATE FVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FVS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}" CMAKE_TOOL="${CMAKE_COMMAND}")
  target_compile_options(test_layer_check PRIVATE ${FVS_WARNINGS})
  add_dependencies(test_layer_check ${PROJECT_NAME}_baselines)

  # Every tool answers --help and refuses an unknown flag, without a master (issue 24).
  catkin_add_gtest(test_tool_usage test/core/test_tool_usage.cpp)
  target_link_libraries(test_tool_usage gtest_main)
  target_compile_definitions(test_tool_usage PRIVATE TOOL_DIR="$<TARGET_FILE_DIR:experiment>"
    PACKAGE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(test_tool_usage PRIVATE ${FVS_WARNINGS})
  add_dependencies(test_tool_usage calibrate demo_supervisor estimator_accuracy experiment extract_features
    feature_demo make_retrain_playback_bag pipeline_latency retrain sweep_driver use_sim_time_guard)

  foreach(t fuzzy_takagi_sugeno_table fuzzy_triangular_partition io_rule_table_file io_yaml_io
            learning_approach learning_desired_trajectory learning_files learning_fmfnn learning_online
            learning_retraining learning_trainer control_session)
    catkin_add_gtest(test_${t} test/core/test_${t}.cpp)
    target_link_libraries(test_${t} ${PROJECT_NAME}_core gtest_main)
    target_compile_options(test_${t} PRIVATE ${FVS_WARNINGS})
  endforeach()

  # Cross-check against fuzzylite itself (test-only dependency). Debian's libfuzzylite.so
  # exports a main(), so the test defines its own.
  find_library(FUZZYLITE_LIBRARY fuzzylite)
  if(NOT FUZZYLITE_LIBRARY)
    message(FATAL_ERROR "libfuzzylite not found: install libfuzzylite-dev (scripts/debian_packages.txt)")
  endif()
  catkin_add_gtest(test_io_fll_export test/core/test_io_fll_export.cpp)
  target_link_libraries(test_io_fll_export ${PROJECT_NAME}_core ${FUZZYLITE_LIBRARY})
  target_compile_options(test_io_fll_export PRIVATE ${FVS_WARNINGS})

  catkin_add_gtest(test_extract_features_tool
    test/core/render_support.cpp
    test/core/test_extract_features_tool.cpp)
  target_link_libraries(test_extract_features_tool ${PROJECT_NAME}_core gtest_main)
  target_compile_definitions(test_extract_features_tool PRIVATE EXTRACT_FEATURES_TOOL="$<TARGET_FILE:extract_features>")
  target_compile_options(test_extract_features_tool PRIVATE ${FVS_WARNINGS})
  add_dependencies(test_extract_features_tool extract_features)

  fvs_rostest(test_feature_extractor_nodelet test/ros/feature_extractor.test
    test/core/render_support.cpp
    test/ros/test_feature_extractor_nodelet.cpp)

  # Images at 1 kHz into the FeatureExtractor: it stays up, answers the newest, memory flat.
  fvs_rostest(test_feature_extractor_load test/ros/feature_extractor_load.test
    test/core/render_support.cpp
    test/ros/test_feature_extractor_load.cpp)

  fvs_rostest(test_fuzzy_estimator_nodelet test/ros/fuzzy_estimator.test
    test/core/render_support.cpp
    test/ros/test_fuzzy_estimator_nodelet.cpp)

  # The pipeline on a camera with fx != fy and an off-centre principal point, against the truth.
  fvs_rostest(test_anisotropic_camera test/ros/anisotropic_camera.test test/ros/test_anisotropic_camera.cpp)

  # Degenerate images and malformed messages into the running pipeline; it servos afterwards.
  fvs_rostest(test_hostile_inputs test/ros/hostile_inputs.test test/ros/test_hostile_inputs.cpp)

  # A component unloaded mid-servo: LOST, the robot stops, the lockstep goes on (issue 26).
  fvs_rostest(test_stale_inputs test/ros/stale_inputs.test test/ros/test_stale_inputs.cpp)

  # A nodelet that cannot start says why on /rosout.
  fvs_rostest(test_startup_errors test/ros/startup_errors.test test/ros/test_startup_errors.cpp)

  fvs_rostest(test_scara_sim_nodelet test/ros/scara_sim.test test/ros/test_scara_sim_nodelet.cpp)

  fvs_rostest(test_servo_controller_nodelet test/ros/servo_controller.test
    test/core/render_support.cpp
    test/ros/test_servo_controller_nodelet.cpp)

  # rviz with the package's config under Xvfb against the pipeline and against a recorded run
  # played back (test/ros/rviz_view_check.py).
  add_rostest(test/ros/rviz_view.test)
  add_rostest(test/ros/rviz_bag_view.test)
  # rostopic echo on every topic of the demo; rosbag info and play on a recording (issue 15).
  add_rostest(test/ros/topics_echo.test)
  # dynparam set changes what one parameter of each cfg documents (issue 15).
  add_rostest(test/ros/dynparam.test)

  fvs_rostest(test_servo_demo test/ros/demo_servo.test test/ros/test_servo_demo.cpp)
  # The same with one process per component (issue 15: the pipeline need not share a manager).
  add_rostest(test/ros/demo_servo_split.test DEPENDENCIES test_servo_demo)
  # ... and on the six-DOF free camera (issue 12): the simulator nodelet in free-camera mode.
  add_rostest(test/ros/demo_servo_free_camera.test DEPENDENCIES test_servo_demo)
  # ... and through another camera than the tables' (issue 23): f = 6 mm, tables of 7.5 mm.
  add_rostest(test/ros/demo_servo_other_camera.test DEPENDENCIES test_servo_demo)
  # ... and through image_proc's rectify nodelet on a distorted camera (issue 23, item 5).
  add_rostest(test/ros/demo_servo_image_proc.test DEPENDENCIES test_servo_demo)
  # ... and with the loop closed through geometry_msgs/TwistStamped (issue 24).
  add_rostest(test/ros/demo_servo_twist.test DEPENDENCIES test_servo_demo)
  # ... with the twist in the tool frame through TF (issue 24, item 2).
  add_rostest(test/ros/demo_servo_twist_tool.test DEPENDENCIES test_servo_demo)
  # Calibration on the robot: record_sweep.launch, then calibrate --bag (issue 24, item 3).
  fvs_rostest(test_calibration_sweep test/ros/calibration_sweep.test test/ros/test_calibration_sweep.cpp)
  target_compile_definitions(test_calibration_sweep PRIVATE CALIBRATE_TOOL="$<TARGET_FILE:calibrate>")
  add_dependencies(test_calibration_sweep calibrate sweep_driver use_sim_time_guard)
  # The plant identified from identification moves recorded on the robot (issues 22 and 24, item 3).
  fvs_rostest(test_identification_moves test/ros/identification_moves.test test/ros/test_identification_moves.cpp)
  target_compile_definitions(test_identification_moves PRIVATE RETRAIN_TOOL="$<TARGET_FILE:retrain>")
  add_dependencies(test_identification_moves retrain sweep_driver use_sim_time_guard)
  # The desired trajectories and the networks from linear moves recorded on the robot (issue 24, item 3).
  fvs_rostest(test_linear_moves test/ros/linear_moves.test test/ros/test_linear_moves.cpp)
  target_compile_definitions(test_linear_moves PRIVATE RETRAIN_TOOL="$<TARGET_FILE:retrain>"
                                                       EXPERIMENT_TOOL="$<TARGET_FILE:experiment>")
  add_dependencies(test_linear_moves retrain experiment sweep_driver use_sim_time_guard)
  # /diagnostics of every nodelet, and a lost target in them (issue 24, item 4).
  fvs_rostest(test_diagnostics test/ros/diagnostics.test test/ros/test_diagnostics.cpp)
  # ... and the whole demo.launch inside a namespace (issue 24, item 5).
  fvs_rostest(test_demo_namespace test/ros/demo_namespace.test test/ros/test_demo_namespace.cpp)
  add_dependencies(test_demo_namespace demo_supervisor use_sim_time_guard)
  # ... and across two hosts: two network namespaces joined by a veth pair, the simulator on one,
  # extractor, estimator and controller on the other (test/ros/two_hosts.sh; needs root).
  catkin_run_tests_target(twohosts demo_servo_two_hosts twohosts-demo_servo_two_hosts.xml
    COMMAND "${PROJECT_SOURCE_DIR}/test/ros/two_hosts.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/twohosts-demo_servo_two_hosts.xml"
    DEPENDENCIES test_servo_demo ${PROJECT_NAME}_nodelets)
  # demo.launch as a user runs it ends cleanly, with the supervisor's last line (issue 24, item 6).
  catkin_run_tests_target(demolaunch demo_launch_ends demolaunch-demo_launch_ends.xml
    COMMAND "${PROJECT_SOURCE_DIR}/test/ros/demo_launch_ends.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/demolaunch-demo_launch_ends.xml"
    DEPENDENCIES demo_supervisor use_sim_time_guard ${PROJECT_NAME}_nodelets)
  # sim.launch leaves /use_sim_time as it found it on a roscore of the user's (issue 24, item 5).
  catkin_run_tests_target(usesimtime use_sim_time_restored usesimtime-use_sim_time_restored.xml
    COMMAND "${PROJECT_SOURCE_DIR}/test/ros/use_sim_time_restored.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/usesimtime-use_sim_time_restored.xml"
    DEPENDENCIES use_sim_time_guard ${PROJECT_NAME}_nodelets)

  # Online learning through the pipeline against the headless training.
  fvs_rostest(test_servo_learning test/ros/servo_learning.test test/ros/test_servo_learning.cpp)
  # Record -> retrain -> reload on a plant with two samples of command delay (issue 22, item 6).
  fvs_rostest(test_late_plant_retrain test/ros/late_plant_retrain.test test/ros/test_late_plant_retrain.cpp)
  target_compile_definitions(test_late_plant_retrain PRIVATE RETRAIN_TOOL="$<TARGET_FILE:retrain>")
  add_dependencies(test_late_plant_retrain retrain)

  # Header, .cfg, config/*.yaml and README agree on every default.
  catkin_add_gtest(test_parameter_defaults test/ros/test_parameter_defaults.cpp)
  fvs_use_ros(test_parameter_defaults)
  target_link_libraries(test_parameter_defaults gtest_main)
  target_compile_definitions(test_parameter_defaults PRIVATE FVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(test_parameter_defaults PRIVATE ${FVS_WARNINGS})

  catkin_add_gtest(test_exact_stamp_pairing test/ros/test_exact_stamp_pairing.cpp)
  fvs_use_ros(test_exact_stamp_pairing)
  target_link_libraries(test_exact_stamp_pairing gtest_main)
  target_compile_options(test_exact_stamp_pairing PRIVATE ${FVS_WARNINGS})

  # Bags of D->T feature trajectories and the retrain tool; no ROS master needed.
  catkin_add_gtest(test_retrain_bags test/ros/test_retrain_bags.cpp)
  fvs_use_ros(test_retrain_bags)
  target_link_libraries(test_retrain_bags gtest_main)
  target_compile_definitions(test_retrain_bags PRIVATE RETRAIN_TOOL="$<TARGET_FILE:retrain>"
    PLOT_TOOL="${PROJECT_SOURCE_DIR}/scripts/plot_experiment")
  target_compile_options(test_retrain_bags PRIVATE ${FVS_WARNINGS})
  add_dependencies(test_retrain_bags retrain ${${PROJECT_NAME}_EXPORTED_TARGETS})
  catkin_add_gtest(test_retrain_closed_loop test/ros/test_retrain_closed_loop.cpp)
  fvs_use_ros(test_retrain_closed_loop)
  target_link_libraries(test_retrain_closed_loop gtest_main)
  target_compile_definitions(test_retrain_closed_loop PRIVATE FVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RETRAIN_TOOL="$<TARGET_FILE:retrain>" EXPERIMENT_TOOL="$<TARGET_FILE:experiment>"
    MAKE_PLAYBACK_BAG="$<TARGET_FILE:make_retrain_playback_bag>")
  target_compile_options(test_retrain_closed_loop PRIVATE ${FVS_WARNINGS})
  add_dependencies(test_retrain_closed_loop retrain experiment make_retrain_playback_bag
    ${${PROJECT_NAME}_EXPORTED_TARGETS})
  # The committed recording the playback rostest plays: test/data/retrain_playback.bag and the
  # tables it was made with, regenerated by this program (see its header and docs/record_retrain.md).
  add_executable(make_retrain_playback_bag test/data/make_retrain_playback_bag.cpp)
  target_include_directories(make_retrain_playback_bag PRIVATE src/tools)
  fvs_use_ros(make_retrain_playback_bag)
  target_compile_options(make_retrain_playback_bag PRIVATE ${FVS_WARNINGS})
  add_dependencies(make_retrain_playback_bag ${${PROJECT_NAME}_EXPORTED_TARGETS})
  install(TARGETS make_retrain_playback_bag RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  fvs_rostest(test_retrain_playback test/ros/retrain_playback.test test/ros/test_retrain_playback.cpp)

  # Benchmarks (Google Benchmark), run by `make bench`; not tests, so never timed against a limit.
  find_package(benchmark REQUIRED)
  add_executable(bench_features bench/bench_features.cpp test/core/render_support.cpp)
  target_link_libraries(bench_features ${PROJECT_NAME}_core benchmark::benchmark)
  target_compile_options(bench_features PRIVATE ${FVS_WARNINGS})
  add_executable(bench_fuzzy bench/bench_fuzzy.cpp)
  target_link_libraries(bench_fuzzy ${PROJECT_NAME}_core benchmark::benchmark)
  target_compile_options(bench_fuzzy PRIVATE ${FVS_WARNINGS})
  add_executable(bench_sim bench/bench_sim.cpp)
  target_link_libraries(bench_sim ${PROJECT_NAME}_core benchmark::benchmark)
  target_compile_definitions(bench_sim PRIVATE FVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(bench_sim PRIVATE ${FVS_WARNINGS})
  add_executable(bench_learning bench/bench_learning.cpp)
  target_link_libraries(bench_learning ${PROJECT_NAME}_core benchmark::benchmark)
  target_compile_options(bench_learning PRIVATE ${FVS_WARNINGS})
  add_executable(bench_control bench/bench_control.cpp)
  target_link_libraries(bench_control ${PROJECT_NAME}_core benchmark::benchmark)
  target_compile_definitions(bench_control PRIVATE FVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(bench_control PRIVATE ${FVS_WARNINGS})
  add_executable(bench_retrain bench/bench_retrain.cpp)
  fvs_use_ros(bench_retrain)
  target_link_libraries(bench_retrain benchmark::benchmark)
  target_compile_options(bench_retrain PRIVATE ${FVS_WARNINGS})
  add_dependencies(bench_retrain ${${PROJECT_NAME}_EXPORTED_TARGETS})
  install(TARGETS bench_control bench_features bench_fuzzy bench_learning bench_retrain bench_sim RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# --- libFuzzer targets (fuzz/), only in the clang workspace of make test-sanitize / make fuzz -
# -DFVS_FUZZ=ON (clang only) builds them; the Makefile sets it there.
if(FVS_FUZZ)
  add_subdirectory(fuzz)
endif()
