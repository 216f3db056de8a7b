# The authenticated pose stream (encoder of the daemon, verifier of the receiver). libsodium for
# HMAC-SHA256; Debian ships it for every architecture the project builds for.
find_path(SODIUM_INCLUDE_DIR sodium.h REQUIRED)
find_library(SODIUM_LIBRARY sodium REQUIRED)
moccd_folder_library(moccd_stream ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC moccd PRIVATE ${SODIUM_LIBRARY})
target_include_directories(moccd_stream PRIVATE ${SODIUM_INCLUDE_DIR})
