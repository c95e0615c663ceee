# libFuzzer targets (make fuzz; docs/sanitizers_and_fuzzing.md). Added by the package's
# CMakeLists.txt only with -DFVS_FUZZ=ON, in the clang workspace that `make test-sanitize` and
# `make fuzz` share, whose CMAKE_CXX_FLAGS already hold -fsanitize=address,undefined.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FVS_FUZZ=ON needs clang (libFuzzer); make fuzz configures clang++-14")
endif()

# Coverage feedback from the code the targets exercise: the core and the ROS library (bag_io).
# The sanitizer runtime linked into the gtests and tools has no-op defaults for these hooks.
target_compile_options(${PROJECT_NAME}_core PRIVATE -fsanitize=fuzzer-no-link)
target_compile_options(${PROJECT_NAME}_ros PRIVATE -fsanitize=fuzzer-no-link)

# Not installed: test programs of this source tree, like the gtests.
#catkin_lint: ignore uninstalled_target
foreach(target rule_table fmfnn trajectory_library quad_detector bag scenario)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} ${PROJECT_NAME}_core)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer ${FVS_WARNINGS})
  target_link_libraries(fuzz_${target} -fsanitize=fuzzer)
endforeach()
fvs_use_ros(fuzz_bag)

# The generated seeds: images in fuzz_quad_detector's layout and small bags.
add_executable(fuzz_make_seeds make_seeds.cpp)
fvs_use_ros(fuzz_make_seeds)
target_compile_options(fuzz_make_seeds PRIVATE ${FVS_WARNINGS})
