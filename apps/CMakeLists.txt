# Command-line programs built on the library. Each is apps/<name>/main.cpp.
file(GLOB CDBCM_APP_DIRS LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS CDBCM_APP_DIRS)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/main.cpp")
    get_filename_component(name "${dir}" NAME)
    add_executable(${name} "${dir}/main.cpp")
    target_link_libraries(${name} PRIVATE cdbcm_dev)
    if(CDBCM_INSTALL)
      install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    endif()
  endif()
endforeach()

# The mill program reads its JSON config with nlohmann_json (Debian's nlohmann-json3-dev).
if(TARGET cdbcm-mill)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(cdbcm-mill PRIVATE nlohmann_json::nlohmann_json)
endif()
