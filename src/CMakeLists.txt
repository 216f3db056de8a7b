# The tracker core: geometry, MOCCD, Kalman bank, tracker. Eigen only; no I/O, no heap after init.
moccd_folder_library(moccd ${CMAKE_CURRENT_SOURCE_DIR}/core PUBLIC Eigen3::Eigen)
target_include_directories(moccd PUBLIC ${PROJECT_SOURCE_DIR}/include)
if(MOCCD_PIXEL_FLOAT)
  # PUBLIC: the layout of Moccd depends on it (include/moccd/moccd.hpp, PixelReal).
  target_compile_definitions(moccd PUBLIC MOCCD_PIXEL_FLOAT)
endif()
add_library(moccd::core ALIAS moccd)

# Init-time file formats (rig, sequence, configuration) on top of yaml-cpp.
moccd_folder_library(moccd_io ${CMAKE_CURRENT_SOURCE_DIR}/io PUBLIC moccd yaml-cpp)
add_library(moccd::io ALIAS moccd_io)

# Optional parts, each in a folder of its own; present folders are built.
foreach(part IN ITEMS render reference eval stream daemon)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# Host tools with MOCCD_BUILD_TOOLS; a tool folder holding a file named FIRMWARE (the daemon and
# its receiver) runs on the sensor head and is built in every build, cross builds included.
file(GLOB tool_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*)
foreach(dir IN LISTS tool_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND (MOCCD_BUILD_TOOLS OR EXISTS ${dir}/FIRMWARE))
    add_subdirectory(${dir})
  endif()
endforeach()
