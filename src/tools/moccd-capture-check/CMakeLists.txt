# Checks a capture backend against real devices: run inside the VM test (scripts/vm-capture-test.sh)
# on vivid (V4L2) and vimc (libcamera), or on the board's own cameras. The libcamera check is
# compiled in where the libcamera backend exists (hal/ is configured after src/, hence the
# generator expressions).
moccd_folder_executable(${CMAKE_CURRENT_SOURCE_DIR} LIBS moccd_hal_v4l2
                        $<TARGET_NAME_IF_EXISTS:moccd_hal_libcamera>)
target_sources(moccd-capture-check PRIVATE
  $<$<TARGET_EXISTS:moccd_hal_libcamera>:${CMAKE_CURRENT_SOURCE_DIR}/with_libcamera/libcamera_check.cpp>)
target_compile_definitions(moccd-capture-check PRIVATE
  $<$<TARGET_EXISTS:moccd_hal_libcamera>:MOCCD_HAVE_LIBCAMERA=1>)
# The no-heap contract measured on real drivers: the tests' allocation counter, compiled in.
target_sources(moccd-capture-check PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/heap_counter.cpp)
target_include_directories(moccd-capture-check PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
