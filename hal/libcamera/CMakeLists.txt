# libcamera capture backend, built only where libcamera is installed (Debian: libcamera-dev). It
# shares the pairing and the pixel conversions of the V4L2 backend.
find_package(PkgConfig QUIET)
set(libcamera_root "")
if(PKG_CONFIG_FOUND AND CMAKE_CROSSCOMPILING AND CMAKE_LIBRARY_ARCHITECTURE)
  # Only the target's own libcamera, never the build host's: the arm64 packages scripts/setup.sh
  # unpacks into build/deps/<arch> (a prefix <root>/usr of CMAKE_PREFIX_PATH), else multiarch's.
  foreach(prefix IN LISTS CMAKE_PREFIX_PATH)
    if(NOT libcamera_root AND EXISTS ${prefix}/lib/${CMAKE_LIBRARY_ARCHITECTURE}/pkgconfig/libcamera.pc)
      get_filename_component(libcamera_root ${prefix} DIRECTORY)
    endif()
  endforeach()
  if(libcamera_root)
    set(ENV{PKG_CONFIG_LIBDIR} ${libcamera_root}/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/pkgconfig)
    set(ENV{PKG_CONFIG_SYSROOT_DIR} ${libcamera_root})
    list(APPEND CMAKE_FIND_ROOT_PATH ${libcamera_root})
  else()
    set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/pkgconfig)
  endif()
endif()
if(PKG_CONFIG_FOUND)
  pkg_check_modules(LIBCAMERA QUIET IMPORTED_TARGET libcamera)
endif()
unset(ENV{PKG_CONFIG_SYSROOT_DIR})
if(NOT LIBCAMERA_FOUND)
  message(STATUS "libcamera not found: moccd_hal_libcamera is not built")
  return()
endif()
message(STATUS "libcamera ${LIBCAMERA_VERSION}: building moccd_hal_libcamera")
moccd_folder_library(moccd_hal_libcamera ${CMAKE_CURRENT_SOURCE_DIR}
                     PUBLIC moccd_hal_v4l2 PkgConfig::LIBCAMERA Threads::Threads)
target_include_directories(moccd_hal_libcamera INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(moccd_hal_libcamera PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
if(libcamera_root)
  # libcamera's own dependencies (gnutls, lttng-ust, libdw, udev ...) were unpacked there too.
  set(arch ${CMAKE_LIBRARY_ARCHITECTURE})
  target_link_options(moccd_hal_libcamera INTERFACE
                      "LINKER:-rpath-link,${libcamera_root}/usr/lib/${arch}:${libcamera_root}/lib/${arch}")
endif()
