# End-to-end tests of the topopose command line on synthetic captures, and on
# the real captures of ../shared/data when present.
topopose_add_test(test_app SOURCES test_app.cpp
  DEPS topopose::io topopose::pipeline nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(test_app topopose)
topopose_add_test(test_app_real SOURCES test_app_real.cpp
  DEPS topopose::io nlohmann_json::nlohmann_json LABELS e2e shared_data)
add_dependencies(test_app_real topopose)
topopose_add_test(test_eval_cli SOURCES test_eval_cli.cpp
  DEPS topopose::io nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(test_eval_cli topopose)
topopose_add_test(test_export_cli SOURCES test_export_cli.cpp
  DEPS topopose::io nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(test_export_cli topopose)

# Runs every example of every --help (BVH takes from ../shared/data).
topopose_add_test(test_help_examples SOURCES test_help_examples.cpp
  DEPS topopose::io opencv_core opencv_imgcodecs LABELS e2e shared_data)
add_dependencies(test_help_examples topopose)

# The front end and the full tool: what each command loads, and that the
# front end hands the other commands to the full tool unchanged.
topopose_add_test(test_startup SOURCES test_startup.cpp
  DEPS topopose::io LABELS e2e)
target_compile_definitions(test_startup PRIVATE TOPOPOSE_FULL_BINARY="$<TARGET_FILE:topopose-full>")
add_dependencies(test_startup topopose)
