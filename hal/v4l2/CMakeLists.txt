# V4L2 capture backend: three (or fewer) grey-scale cameras through mmap streaming, paired into
# frame sets. Linux only; every system call goes through the V4l2System seam (v4l2_system.hpp).
moccd_folder_library(moccd_hal_v4l2 ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC moccd_hal_common)
target_include_directories(moccd_hal_v4l2 INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(moccd_hal_v4l2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
