# Configure, build and run a tiny consumer project against cdbcm in the two ways a
# user consumes it: find_package() from an installed prefix and add_subdirectory().
foreach(mode IN ITEMS installed subdirectory)
  add_test(NAME consumers/${mode}
    COMMAND ${CMAKE_COMMAND}
      -DMODE=${mode}
      -DCDBCM_SOURCE=${PROJECT_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${mode}
      -DCXX=${CMAKE_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
  set_tests_properties(consumers/${mode} PROPERTIES LABELS consumers TIMEOUT 600)
endforeach()
