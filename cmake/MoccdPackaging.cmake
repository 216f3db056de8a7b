# The sensor head's Debian package (CPack DEB, `cpack -G DEB` in a build tree): moccd-trackd and
# moccd-recv, the example configuration as /etc/moccd/moccd-trackd.yaml (a conffile), the systemd
# unit and the maintainer scripts of packaging/debian. The aarch64 build makes the arm64 package,
# the host build its amd64 twin.
if(NOT TARGET moccd-trackd OR NOT TARGET moccd-recv)
  return()
endif()

install(TARGETS moccd-trackd moccd-recv RUNTIME DESTINATION bin COMPONENT daemon)
install(FILES ${PROJECT_SOURCE_DIR}/config/moccd-trackd.example.yaml
        DESTINATION /etc/moccd RENAME moccd-trackd.yaml COMPONENT daemon)
install(FILES ${PROJECT_SOURCE_DIR}/config/moccd-trackd.example.yaml
              ${PROJECT_SOURCE_DIR}/docs/pose-stream.md ${PROJECT_SOURCE_DIR}/docs/integration.md
        DESTINATION share/doc/moccd-trackd COMPONENT daemon)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/moccd-trackd.service
        DESTINATION /lib/systemd/system COMPONENT daemon)

if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(deb_arch arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set(deb_arch amd64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(deb_arch armhf)
else()
  set(deb_arch ${CMAKE_SYSTEM_PROCESSOR})
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME moccd-trackd)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "moccd maintainers <moccd@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "markerless hand-forearm tracker and authenticated pose stream")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL daemon)
set(CPACK_COMPONENTS_GROUPING ALL_COMPONENTS_IN_ONE)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${deb_arch})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# Named, not computed: dpkg-shlibdeps cannot see the arm64 libraries' symbols files from here.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6 (>= 2.34), libstdc++6 (>= 12), libsodium23 (>= 1.0.18), libsystemd0, libyaml-cpp0.7, passwd")
if(TARGET moccd_hal_libcamera)  # the daemon links it where it is built
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", libcamera0.0.3")
endif()
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/packaging/debian/postinst ${PROJECT_SOURCE_DIR}/packaging/debian/prerm
    ${PROJECT_SOURCE_DIR}/packaging/debian/postrm ${PROJECT_SOURCE_DIR}/packaging/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
set(CPACK_STRIP_FILES ON)
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_BINARY_DIR}/packages)
include(CPack)
