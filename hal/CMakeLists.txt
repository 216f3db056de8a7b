# Capture interface and the backends. hal_common holds the pieces all backends share.
moccd_folder_library(moccd_hal_common ${CMAKE_CURRENT_SOURCE_DIR}/common PUBLIC moccd)
target_include_directories(moccd_hal_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

foreach(backend IN ITEMS file v4l2 libcamera)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${backend}/CMakeLists.txt)
    add_subdirectory(${backend})
  endif()
endforeach()
