# moccd-eval: runs a method on sequences through the file HAL and scores it (paper section 5).
# Host tool: OpenCV writes the PNG overlays and plots.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
set(libs moccd_eval moccd_hal_file moccd_io Threads::Threads ${OpenCV_LIBS})
if(TARGET moccd_reference)
  list(APPEND libs moccd_reference)
endif()
moccd_folder_executable(${CMAKE_CURRENT_SOURCE_DIR} LIBS ${libs})
if(TARGET moccd_reference)
  target_compile_definitions(moccd-eval PRIVATE MOCCD_HAVE_REFERENCE=1)
endif()

# End to end: a tiny sequence written by the test, one run, the JSON checked, the error cases.
# Needs python3 (scripts/setup.sh installs it).
if(MOCCD_BUILD_TESTS)
  add_test(NAME moccd_eval.end_to_end
           COMMAND ${PROJECT_SOURCE_DIR}/tests/eval_tool/end_to_end.sh $<TARGET_FILE:moccd-eval>)
  # scripts/compare-runs.py on reports of known differences and on two runs of this tool.
  add_test(NAME moccd_eval.compare_runs
           COMMAND ${PROJECT_SOURCE_DIR}/tests/eval_tool/compare_runs.sh $<TARGET_FILE:moccd-eval>)
  # scripts/compare-settings.sh: a candidate against the defaults on a suite of the tiny sequence.
  add_test(NAME moccd_eval.compare_settings
           COMMAND ${PROJECT_SOURCE_DIR}/tests/eval_tool/compare_settings.sh $<TARGET_FILE:moccd-eval>)
  # The three-filter bank on the rendered screw-tightening sequence s03 (issue 6). Optimised builds
  # only: a sanitised renderer would take minutes for its 360 images, and the limits are figures of
  # the optimised build (docs/results.md).
  if(TARGET moccd_render AND NOT MOCCD_SANITIZE)  # moccd-render is built with its library
    add_test(NAME moccd_eval.screw_tracking
             COMMAND ${PROJECT_SOURCE_DIR}/tests/eval_tool/screw_tracking.sh
                     $<TARGET_FILE:moccd-render> $<TARGET_FILE:moccd-eval>)
    # The same at twice the speed: the reversals as quick as the filters are sized for.
    add_test(NAME moccd_eval.screw_tracking_fast
             COMMAND ${PROJECT_SOURCE_DIR}/tests/eval_tool/screw_tracking.sh
                     $<TARGET_FILE:moccd-render> $<TARGET_FILE:moccd-eval> 2)
  endif()
endif()
