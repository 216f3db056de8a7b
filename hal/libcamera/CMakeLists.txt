# libcamera capture backend, built only where libcamera is installed (Debian: libcamera-dev). It
# shares the pairing and the pixel conversions of the V4L2 backend.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND AND CMAKE_CROSSCOMPILING AND CMAKE_LIBRARY_ARCHITECTURE)
  # Only the target's own libcamera (libcamera-dev:arm64), never the build host's.
  set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/pkgconfig)
endif()
if(PKG_CONFIG_FOUND)
  pkg_check_modules(LIBCAMERA QUIET IMPORTED_TARGET libcamera)
endif()
if(NOT LIBCAMERA_FOUND)
  message(STATUS "libcamera not found: moccd_hal_libcamera is not built")
  return()
endif()
message(STATUS "libcamera ${LIBCAMERA_VERSION}: building moccd_hal_libcamera")
moccd_folder_library(moccd_hal_libcamera ${CMAKE_CURRENT_SOURCE_DIR}
                     PUBLIC moccd_hal_v4l2 PkgConfig::LIBCAMERA Threads::Threads)
target_include_directories(moccd_hal_libcamera INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(moccd_hal_libcamera PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
