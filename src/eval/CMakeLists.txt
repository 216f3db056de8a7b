# Evaluation: scoring as the paper's section 5.2 defines it, the JSON report and the histogram,
# and what the evaluation tools read alike (tool_input). Host-side code (it allocates); the
# firmware does not link it.
moccd_folder_library(moccd_eval ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC moccd moccd_io)
