# Integration and end-to-end tests: each area has its own folder and CMakeLists.txt.
foreach(area vo_integration report e2e bad_inputs faults scoring)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
