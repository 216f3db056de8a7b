# The tracking daemon's parts (config, pipeline threads, stream output, systemd), as a library so
# that tests drive the very pipeline moccd-trackd runs. libsystemd for readiness and the watchdog.
find_path(SYSTEMD_INCLUDE_DIR systemd/sd-daemon.h REQUIRED)
find_library(SYSTEMD_LIBRARY systemd REQUIRED)
moccd_folder_library(moccd_daemon ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC moccd moccd_io moccd_stream moccd_hal_common moccd_hal_file moccd_hal_v4l2 Threads::Threads
  PRIVATE ${SYSTEMD_LIBRARY} yaml-cpp)
target_include_directories(moccd_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(moccd_daemon PRIVATE ${SYSTEMD_INCLUDE_DIR})
# hal: libcamera where the backend is built (hal/ is configured after src/: generator expression).
target_compile_definitions(moccd_daemon PRIVATE
  $<$<TARGET_EXISTS:moccd_hal_libcamera>:MOCCD_HAVE_LIBCAMERA=1>)
