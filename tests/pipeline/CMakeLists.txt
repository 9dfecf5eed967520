topopose_add_test(test_pipeline SOURCES test_frame_pipeline.cpp DEPS topopose::pipeline)
target_include_directories(test_pipeline PRIVATE ${PROJECT_SOURCE_DIR}/tests/thinning)
