# The pose stream's receiver: the daemon's test peer and the integrator's first look at the stream.
moccd_folder_executable(${CMAKE_CURRENT_SOURCE_DIR} LIBS moccd_stream)
