# Fault tests: mcvo render / run killed midway (SIGKILL, SIGTERM, SIGINT). Every cases/<name>.sh is
# one ctest `faults.<name>`, run by the bad-input runner (tests/bad_inputs/run_case.sh) with the
# same helpers plus those of faults_lib.sh.
file(GLOB MCVO_FAULT_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.sh)
foreach(case_file ${MCVO_FAULT_CASES})
  get_filename_component(case_name ${case_file} NAME_WE)
  add_test(NAME faults.${case_name}
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bad_inputs/run_case.sh ${case_file})
  set_tests_properties(faults.${case_name} PROPERTIES
    ENVIRONMENT "MCVO=$<TARGET_FILE:mcvo>;SRC=${PROJECT_SOURCE_DIR}"
    TIMEOUT 300
    LABELS faults)
endforeach()
