# The HTML report: spec/data/escaping checks (Catch2) and a rendering check in headless Chromium.
# sample_run.cpp uses results_json() from framework/src/experiment/outputs.hpp (libsfx-internal).
sfx_add_test(test_report SOURCES report_test.cpp sample_run.cpp)
target_include_directories(test_report PRIVATE "${PROJECT_SOURCE_DIR}/framework/src")
target_link_libraries(test_report PRIVATE nlohmann_json::nlohmann_json)

add_executable(report_sample sample_page.cpp sample_run.cpp)
target_include_directories(report_sample PRIVATE "${PROJECT_SOURCE_DIR}/framework/src")
target_link_libraries(report_sample PRIVATE sfx nlohmann_json::nlohmann_json)

# scripts/check_report.sh exits 77 when Chromium is not installed: reported as skipped.
set(check "${PROJECT_SOURCE_DIR}/scripts/check_report.sh")
set(page "${CMAKE_CURRENT_BINARY_DIR}/sample-report.html")
set(broken "${CMAKE_CURRENT_BINARY_DIR}/sample-report-broken.html")
set(big "${CMAKE_CURRENT_BINARY_DIR}/sample-report-200.html")
add_test(NAME report.sample_page COMMAND report_sample "${page}")
add_test(NAME report.sample_page_broken COMMAND report_sample "${broken}" --broken)
add_test(NAME report.sample_page_200 COMMAND report_sample "${big}" 5 --descriptors 200)
add_test(NAME report.renders_in_chromium COMMAND bash "${check}" "${page}")
# 200 descriptors: short legends, the mapping x measuring grids, no Vega warning.
add_test(NAME report.renders_in_chromium_200_descriptors COMMAND bash "${check}" "${big}")
# Picking a descriptor in the selector redraws the all-models PR chart with its curve.
add_test(NAME report.selector_adds_a_curve_in_chromium
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_selector.sh" "${big}")
# The checker itself must fail on a page whose chart does not draw, naming the chart.
add_test(NAME report.chromium_check_catches_a_broken_chart COMMAND bash "${check}" "${broken}")
set_tests_properties(report.sample_page report.sample_page_broken report.sample_page_200 PROPERTIES FIXTURES_SETUP report_pages LABELS report)
set_tests_properties(report.renders_in_chromium report.renders_in_chromium_200_descriptors
  report.selector_adds_a_curve_in_chromium PROPERTIES
  FIXTURES_REQUIRED report_pages SKIP_RETURN_CODE 77 LABELS report TIMEOUT 180)
set_tests_properties(report.chromium_check_catches_a_broken_chart PROPERTIES
  FIXTURES_REQUIRED report_pages SKIP_RETURN_CODE 77 LABELS report TIMEOUT 180
  PASS_REGULAR_EXPRESSION "only 15 of 16 charts were drawn.*chart-recall holds no rendered")
