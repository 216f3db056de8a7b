# 64-bit ARM boards (Cortex-A53/A72 class), Debian's g++-aarch64-linux-gnu.
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(MOCCD_TARGET_TRIPLE aarch64-linux-gnu)
set(MOCCD_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/arm-linux-base.cmake)
