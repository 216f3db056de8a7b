# Included by ctest after the test groups are listed (tests/CMakeLists.txt). ctest -j starts the
# tests of higher COST first; without one (a fresh clone has no Testing/Temporary/CTestCostData.txt)
# it started the longest tests last, so that each ran alone on one core at the end of a test stage.
# The costs are CI's seconds in its slowest preset (host-debug with clang, or aarch64 under qemu;
# the run of 41e396e); only their order matters. Names of tests a preset does not have are ignored.
foreach(entry IN ITEMS
    moccd_test_render.Renderer=132 moccd_test_tracker.TrackerLoop=59
    moccd_test_reliability.FaultsTimingAndFreeze=32 moccd_test_reliability.FaultsCameraLoss=31
    moccd_test_reliability.Determinism=29 moccd_test_reliability.FaultsCorruptImages=29
    moccd_eval.end_to_end=26 moccd_test_reliability.DaemonCameraScreen=24
    moccd_test_reliability.DaemonFrozenCamera=23 moccd_eval.screw_tracking=20 moccd_eval.screw_tracking_fast=20
    moccd_test_daemon.DaemonPipeline=14 moccd_trackd_end_to_end=14 moccd_eval.compare_runs=12
    moccd_test_reliability.CameraScreen=12)
  string(REPLACE "=" ";" entry "${entry}")
  list(GET entry 0 name)
  list(GET entry 1 cost)
  set_tests_properties(${name} PROPERTIES COST ${cost})
endforeach()
