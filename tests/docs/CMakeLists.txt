# The public API is documented: doxygen (docs/Doxyfile) reports no warning.
# Needs no build; run alone with `ctest --test-dir build -R api_docs`.
add_test(NAME api_docs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_api_docs.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(api_docs PROPERTIES LABELS unit TIMEOUT 300)

# The code examples of the documentation compile against the real API (an
# object library: built with everything, linked into nothing, never run).
add_library(topopose_doc_examples OBJECT stage_examples.cpp)
target_link_libraries(topopose_doc_examples PRIVATE
  topopose::hull topopose::thinning topopose::graph topopose::matching topopose::pipeline
  topopose::sequence topopose::render topopose::io)
topopose_set_warnings(topopose_doc_examples)
