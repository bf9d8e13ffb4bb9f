# The bad-input corpus: every cases/<name>.sh is one ctest `bad_inputs.<name>`, run by
# run_case.sh in a fresh temporary folder with the helpers documented there.
file(GLOB MCVO_BAD_INPUT_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.sh)
foreach(case_file ${MCVO_BAD_INPUT_CASES})
  get_filename_component(case_name ${case_file} NAME_WE)
  add_test(NAME bad_inputs.${case_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh ${case_file})
  set_tests_properties(bad_inputs.${case_name} PROPERTIES
    ENVIRONMENT "MCVO=$<TARGET_FILE:mcvo>;SRC=${PROJECT_SOURCE_DIR}"
    TIMEOUT 120
    LABELS bad_inputs)
endforeach()
