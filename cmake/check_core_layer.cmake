# Fails the build when an object of fuzzy_visual_servo_core included a ROS header: one of a ROS
# package's headers, a generated message or dynamic_reconfigure header (devel/include), or the
# package's own ROS layer (include/fuzzy_visual_servo/ros/). Debian installs ROS headers in
# /usr/include, on every compiler's path, so include directories alone cannot keep them out;
# the compiler's dependency files (*.o.d) say what each object did read.
#
# cmake -DOBJECT_DIR=<core target dir> -DROS_PACKAGES=<a;b;...> -DPACKAGE_INCLUDE=<include/pkg>
#       -DDEVEL_INCLUDE=<devel/include> -DLIBRARY=<the core library> -P check_core_layer.cmake
# On failure the library is removed, so that the next build links and checks it again.
file(GLOB_RECURSE depfiles "${OBJECT_DIR}/*.o.d")
if(NOT depfiles)
  message(WARNING "check_core_layer: no compiler dependency files in ${OBJECT_DIR} (a generator that "
                  "keeps no *.o.d files); the core's layering was not checked")
  return()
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
  message(FATAL_ERROR "fuzzy_visual_servo_core must stay ROS-free, but its objects included:\n  ${listing}\n"
                      "Move the code that needs ROS to src/ros/ (the fuzzy_visual_servo_ros library).")
endif()
list(LENGTH depfiles count)
message(STATUS "check_core_layer: ${count} objects of the core, none includes a ROS header")
