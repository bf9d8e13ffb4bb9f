# Integration and end-to-end tests: each area has its own folder and CMakeLists.txt.
# Each is required: a missing folder is a configure error, not a silently smaller suite.
foreach(area vo_integration report e2e bad_inputs faults scoring)
  add_subdirectory(${area})
endforeach()
