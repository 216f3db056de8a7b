# Debian's CppUTestConfig.cmake points at a wrong prefix, so the two static libraries are found
# directly (this works for the host and for multiarch cross builds alike).
find_path(CppUTest_INCLUDE_DIR CppUTest/TestHarness.h)
find_library(CppUTest_LIBRARY CppUTest)
find_library(CppUTestExt_LIBRARY CppUTestExt)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CppUTest
  REQUIRED_VARS CppUTest_LIBRARY CppUTestExt_LIBRARY CppUTest_INCLUDE_DIR)
if(CppUTest_FOUND AND NOT TARGET CppUTest::CppUTest)
  add_library(CppUTest::CppUTest STATIC IMPORTED)
  set_target_properties(CppUTest::CppUTest PROPERTIES
    IMPORTED_LOCATION ${CppUTest_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES ${CppUTest_INCLUDE_DIR})
  add_library(CppUTest::CppUTestExt STATIC IMPORTED)
  set_target_properties(CppUTest::CppUTestExt PROPERTIES
    IMPORTED_LOCATION ${CppUTestExt_LIBRARY} INTERFACE_LINK_LIBRARIES CppUTest::CppUTest)
endif()
