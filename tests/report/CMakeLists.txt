# The HTML report in a real browser (headless Chromium): needs the experiments runner library.
mcvo_add_test(mcvo_report_browser_tests PREFIX report.
  SOURCES report_browser_test.cpp
  LIBS mcvo::runner opencv_core opencv_imgcodecs)
target_compile_definitions(mcvo_report_browser_tests PRIVATE
  MCVO_REPORT_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}")
