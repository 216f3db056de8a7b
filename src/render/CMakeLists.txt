# The synthetic benchmark renderer (docs: dataset-format.md). Host only: it reads the background
# photographs with OpenCV and is never part of the firmware, so a cross build skips it.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
moccd_folder_library(moccd_render ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC moccd moccd_io Threads::Threads opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(moccd_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${OpenCV_INCLUDE_DIRS})
target_precompile_headers(moccd_render PRIVATE ${MOCCD_PCH_HEADERS})  # CI time: 15 files
