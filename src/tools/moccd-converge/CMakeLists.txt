# moccd-converge: convergence radius of one MOCCD fit on recorded sequences (host tool).
moccd_folder_executable(${CMAKE_CURRENT_SOURCE_DIR} LIBS moccd moccd_eval moccd_render moccd_hal_file moccd_io)

if(MOCCD_BUILD_TESTS)
  add_test(NAME moccd_converge.end_to_end
           COMMAND ${PROJECT_SOURCE_DIR}/tests/eval_tool/converge_end_to_end.sh
                   $<TARGET_FILE:moccd-converge>)
endif()
