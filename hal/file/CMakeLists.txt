# Replays recorded sequences (docs: sequence format) as if they came from the cameras.
moccd_folder_library(moccd_hal_file ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC moccd_hal_common moccd_io)
target_include_directories(moccd_hal_file INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
