# The synthetic benchmark renderer (host only, like the library it uses).
if(TARGET moccd_render)
  moccd_folder_executable(${CMAKE_CURRENT_SOURCE_DIR} LIBS moccd_render)
endif()
