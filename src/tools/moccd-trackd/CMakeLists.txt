# The sensor head's tracking daemon (needs the moccd_daemon library, see src/daemon).
if(NOT TARGET moccd_daemon)
  return()
endif()
# hal: libcamera where the backend is built (hal/ is configured after src/: generator expressions).
moccd_folder_executable(${CMAKE_CURRENT_SOURCE_DIR} LIBS moccd_daemon
                        $<TARGET_NAME_IF_EXISTS:moccd_hal_libcamera>)
target_compile_definitions(moccd-trackd PRIVATE
  $<$<TARGET_EXISTS:moccd_hal_libcamera>:MOCCD_HAVE_LIBCAMERA=1>)

# The soak build (scripts/soak.sh, docs/reliability.md): the same daemon with the test suite's
# allocation counter, reporting every heap allocation after init. Host test builds only, never
# installed or packaged; the sanitizers own malloc, so not there.
if(MOCCD_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING AND NOT MOCCD_SANITIZE)
  add_executable(moccd-trackd-soak moccd_trackd.cpp ${PROJECT_SOURCE_DIR}/tests/support/heap_counter.cpp)
  target_link_libraries(moccd-trackd-soak PRIVATE moccd_build_flags moccd_daemon
                        $<TARGET_NAME_IF_EXISTS:moccd_hal_libcamera>)
  target_include_directories(moccd-trackd-soak PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(moccd-trackd-soak PRIVATE MOCCD_TRACKD_COUNT_HEAP=1
    $<$<TARGET_EXISTS:moccd_hal_libcamera>:MOCCD_HAVE_LIBCAMERA=1>)
endif()

# End-to-end tests (tests/daemon_e2e, shell scripts over 127.0.0.1): on the host the daemon against
# the receiver; in the aarch64 build the package through scripts/flash.sh into a root file system,
# run there under qemu.
if(MOCCD_BUILD_TESTS AND TARGET moccd-recv)
  set(e2e ${PROJECT_SOURCE_DIR}/tests/daemon_e2e)
  if(NOT CMAKE_CROSSCOMPILING)
    add_test(NAME moccd_trackd_end_to_end
             COMMAND bash ${e2e}/host_end_to_end.sh $<TARGET_FILE:moccd-trackd> $<TARGET_FILE:moccd-recv>)
    # A safety net above the scripts' own (tests/daemon_e2e/common.sh: replay_timeout), not a speed bound.
    set_tests_properties(moccd_trackd_end_to_end PROPERTIES TIMEOUT 1800)
    if(TARGET moccd-trackd-soak)
      add_test(NAME moccd_trackd_soak_short
               COMMAND bash ${e2e}/soak_short.sh $<TARGET_FILE:moccd-trackd-soak> $<TARGET_FILE:moccd-recv>)
      set_tests_properties(moccd_trackd_soak_short PROPERTIES TIMEOUT 300)
    endif()
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    add_test(NAME moccd_trackd_flash_rootfs
             COMMAND bash ${e2e}/flash_rootfs.sh ${PROJECT_BINARY_DIR} ${CMAKE_CROSSCOMPILING_EMULATOR})
    set_tests_properties(moccd_trackd_flash_rootfs PROPERTIES TIMEOUT 600)
  endif()
endif()
