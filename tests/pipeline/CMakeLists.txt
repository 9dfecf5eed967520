topopose_add_test(test_pipeline SOURCES test_frame_pipeline.cpp test_grid_fit.cpp DEPS topopose::pipeline topopose::io)
target_include_directories(test_pipeline PRIVATE ${PROJECT_SOURCE_DIR}/tests/thinning)
if(TARGET topopose_synth)
  # A synthetic room seen by one depth sensor: the cloud voxelizer's subject
  # and the pipeline on it.
  topopose_add_test(test_scene SOURCES test_scene.cpp DEPS topopose::pipeline topopose::synth)
  # The pipeline from silhouettes, depth images, a skeleton and a tree.
  topopose_add_test(test_frame_inputs SOURCES test_frame_inputs.cpp
    DEPS topopose::pipeline topopose::synth topopose::io)
endif()
if(TARGET topopose_synth)
  topopose_add_test(test_scene_cli SOURCES test_scene_cli.cpp
    DEPS topopose::synth topopose::io nlohmann_json::nlohmann_json LABELS e2e)
  add_dependencies(test_scene_cli topopose)
  # run, then tree --model and match on its saved stages: the same labels.
  topopose_add_test(test_stage_chain_cli SOURCES test_stage_chain_cli.cpp
    DEPS topopose::io LABELS e2e)
  add_dependencies(test_stage_chain_cli topopose)
endif()
