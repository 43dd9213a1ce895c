# Configure, build and run a tiny consumer project against cdbcm in the ways a user consumes
# it: find_package() from an installed prefix, add_subdirectory(), and the README's sequence
# (configure, install with nothing built, find_package, the README's snippet built and run).
foreach(mode IN ITEMS installed subdirectory install_without_build)
  add_test(NAME consumers/${mode}
    COMMAND ${CMAKE_COMMAND}
      -DMODE=${mode}
      -DCDBCM_SOURCE=${PROJECT_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${mode}
      -DCXX=${CMAKE_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
  set_tests_properties(consumers/${mode} PROPERTIES LABELS consumers TIMEOUT 600)
endforeach()
