# Runs the image-structure check of the camera screen (hal/image_structure.hpp) on every image of
# recorded sequences: the evidence that the threshold leaves real-looking images in.
moccd_folder_executable(${CMAKE_CURRENT_SOURCE_DIR} LIBS moccd_hal_file moccd_io)
