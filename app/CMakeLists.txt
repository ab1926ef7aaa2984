add_subdirectory(cli)
if(IMUTRACE_BUILD_GUI)
  add_subdirectory(gui)
endif()
