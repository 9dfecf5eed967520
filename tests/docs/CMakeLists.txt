# The public API is documented: doxygen (docs/Doxyfile) reports no warning.
# Needs no build; run alone with `ctest --test-dir build -R api_docs`.
add_test(NAME api_docs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_api_docs.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(api_docs PROPERTIES LABELS unit TIMEOUT 300)
