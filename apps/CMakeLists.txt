# Command-line programs built on the library. Each is apps/<name>/main.cpp; apps/common/ holds
# their shared command-line convention (cli.hpp, on CLI11).
file(GLOB CDBCM_APP_DIRS LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS CDBCM_APP_DIRS)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/main.cpp")
    get_filename_component(name "${dir}" NAME)
    add_executable(${name} "${dir}/main.cpp")
    target_link_libraries(${name} PRIVATE cdbcm_dev cdbcm_cli)
    if(CDBCM_INSTALL)
      # OPTIONAL: `cmake --install` right after configuring installs the headers and the package
      # files and skips the programs that were not built; COMPONENT programs installs them alone
      # (`cmake --install build --component programs`).
      install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT programs OPTIONAL)
    endif()
  endif()
endforeach()

# The mill program reads its JSON config with nlohmann_json (Debian's nlohmann-json3-dev).
if(TARGET cdbcm-mill)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(cdbcm-mill PRIVATE nlohmann_json::nlohmann_json)
endif()

# numerics.sweep = "partitioned" sweeps the parts of the contact graph on OpenMP threads when OpenMP
# is found (cdbcm::openmp); without it the same parts run one after the other, with the same bits.
if(TARGET cdbcm-mill AND TARGET cdbcm::openmp)
  target_link_libraries(cdbcm-mill PRIVATE cdbcm::openmp)
endif()
