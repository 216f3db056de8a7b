# The reference methods of the paper's comparison (particle filter, 3D active contours). They run
# on the evaluation host, not in the firmware loop: threads and heap are allowed here. Host only
# like the renderer: only host tools and the HOST_ONLY tests/reference use them, so a cross build
# skips them (CI time).
if(CMAKE_CROSSCOMPILING)
  return()
endif()
moccd_folder_library(moccd_reference ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC moccd Threads::Threads)
