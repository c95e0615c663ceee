# Fails the build when an object of a ROS-free library (fuzzy_visual_servo_core, _baselines)
# included a ROS header: one of a ROS package's headers, a generated message or
# dynamic_reconfigure header (devel/include), or the package's own ROS layer
# (include/fuzzy_visual_servo/ros/). Debian installs ROS headers in /usr/include, on every
# compiler's path, so include directories alone cannot keep them out; the compiler's dependency
# files (*.o.d) say what each object did read.
#
# cmake -DNAME=<library> -DOBJECT_DIR=<its target dir> -DROS_PACKAGES=<a;b;...>
#       -DPACKAGE_INCLUDE=<include/pkg> -DDEVEL_INCLUDE=<devel/include> [-DLIBRARY=<the library>]
#       [-DSKIP=ON] -P check_ros_free_layer.cmake
# It fails closed: without dependency files (a generator that keeps none, e.g. Ninja's
# .ninja_deps) nothing was checked, and that is an error unless SKIP says so (configure with
# -Dfuzzy_visual_servo_SKIP_LAYER_CHECK=ON). On failure the library is removed, so that the next build links
# and checks it again. test/core/test_layer_check.cpp shows it failing.
if(NOT NAME)
  set(NAME "the library")
endif()
if(SKIP)
  message(WARNING "check_ros_free_layer: ${NAME}: not checked (fuzzy_visual_servo_SKIP_LAYER_CHECK is ON)")
  return()
endif()
file(GLOB_RECURSE depfiles "${OBJECT_DIR}/*.o.d")
if(NOT depfiles)
  if(LIBRARY)
    file(REMOVE "${LIBRARY}")
  endif()
  message(FATAL_ERROR "check_ros_free_layer: ${NAME}: no compiler dependency files (*.o.d) in ${OBJECT_DIR}, "
                      "so whether its objects stay ROS-free cannot be checked. Build with a generator that "
                      "keeps them (Unix Makefiles, as catkin_make does), or configure with "
                      "-Dfuzzy_visual_servo_SKIP_LAYER_CHECK=ON to build unchecked.")
endif()
set(patterns "^${PACKAGE_INCLUDE}/ros/" "^${DEVEL_INCLUDE}/")
list(REMOVE_DUPLICATES ROS_PACKAGES)
foreach(package IN LISTS ROS_PACKAGES)
  list(APPEND patterns "^/usr/include/${package}/" "^/opt/ros/[^/]+/include/${package}/")
endforeach()
set(violations "")
foreach(depfile IN LISTS depfiles)
  file(READ "${depfile}" text)
  string(REPLACE "\\\n" " " text "${text}")
  string(REGEX REPLACE "[ \t\r\n]+" ";" entries "${text}")
  foreach(entry IN LISTS entries)
    foreach(pattern IN LISTS patterns)
      if(entry MATCHES "${pattern}")
        get_filename_component(object "${depfile}" NAME_WE)
        list(APPEND violations "${object}: ${entry}")
        break()
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations)
  list(REMOVE_DUPLICATES violations)
  string(REPLACE ";" "\n  " listing "${violations}")
  if(LIBRARY)
    file(REMOVE "${LIBRARY}")
  endif()
  message(FATAL_ERROR "${NAME} must stay ROS-free, but its objects included:\n  ${listing}\n"
                      "Move the code that needs ROS to src/ros/ (the fuzzy_visual_servo_ros library).")
endif()
list(LENGTH depfiles count)
message(STATUS "check_ros_free_layer: ${count} objects of ${NAME}, none includes a ROS header")
