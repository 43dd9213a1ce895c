# Each numbered example folder holds one program (main.cpp) and a README. Their command lines
# follow the programs' convention (apps/common/cli.hpp, on CLI11).
file(GLOB CDBCM_EXAMPLE_DIRS LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*")
foreach(dir IN LISTS CDBCM_EXAMPLE_DIRS)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/main.cpp")
    get_filename_component(name "${dir}" NAME)
    add_executable(example_${name} "${dir}/main.cpp")
    target_link_libraries(example_${name} PRIVATE cdbcm_dev cdbcm_cli)
    set_target_properties(example_${name} PROPERTIES OUTPUT_NAME ${name})
  endif()
endforeach()
