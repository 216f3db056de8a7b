# Included by ctest after the test groups are listed (tests/CMakeLists.txt). ctest -j starts the
# tests of higher COST first; without one (a fresh clone has no Testing/Temporary/CTestCostData.txt)
# it started the longest tests last, so that each ran alone on one core at the end of a test stage.
# The costs are CI's seconds in its slowest preset (host-debug, or aarch64 under qemu); only their
# order matters. Names of tests a preset does not have are ignored.
foreach(entry IN ITEMS
    moccd_test_render.Renderer=102 moccd_test_tracker.TrackerLoop=67
    moccd_test_reliability.FaultsCorruptImages=32 moccd_test_reliability.FaultsCameraLoss=22
    moccd_test_reliability.Determinism=21 moccd_test_reliability.FaultsTimingAndFreeze=19
    moccd_test_reliability.DaemonFrozenCamera=17 moccd_test_reliability.DaemonCameraScreen=17
    moccd_eval.end_to_end=12 moccd_trackd_end_to_end=12 moccd_test_reliability.CameraScreen=11
    moccd_test_daemon.DaemonPipeline=10)
  string(REPLACE "=" ";" entry "${entry}")
  list(GET entry 0 name)
  list(GET entry 1 cost)
  set_tests_properties(${name} PROPERTIES COST ${cost})
endforeach()
