# The sensor head's tracking daemon.
moccd_folder_executable(${CMAKE_CURRENT_SOURCE_DIR} LIBS moccd_daemon)
