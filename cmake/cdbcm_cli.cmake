# The programs' and examples' command-line convention (apps/common/cli.hpp) on CLI11, Debian's
# libcli11-dev. Only the programs link it: the library target never does, so a user of the
# installed headers does not need CLI11.
if(NOT TARGET cdbcm_cli)  # included once, from the top-level CMakeLists.txt
  find_package(CLI11 2.1 CONFIG REQUIRED)
  add_library(cdbcm_cli INTERFACE)
  target_include_directories(cdbcm_cli INTERFACE "${PROJECT_SOURCE_DIR}/apps")
  target_link_libraries(cdbcm_cli INTERFACE CLI11::CLI11)
endif()
