# Perception tests: one executable, perception_tests.

conchrc_add_test(perception_tests
  SOURCES
    # product defect detection
    qr_decoder_test.cc
    inspection_label_test.cc
    invariant_test.cc
    defect_inspector_test.cc
    visual_defect_classifier_test.cc
    scene_perception_test.cc
    static_pose_filter_test.cc
    cylinder_unwrap_test.cc
    tag_view_data_test.cc
    visual_view_data_test.cc
    # human activity recognition
    signal_filter_test.cc
    gmm_test.cc
    gmr_test.cc
    gesture_model_test.cc
    gesture_decision_test.cc
    gesture_classifier_test.cc
    accel_dataset_test.cc
    har_evaluation_test.cc
    har_lookalike_test.cc
  # conchrc::twin for the texture generators that render the inspection tests' inputs.
  LIBS conchrc::perception conchrc::twin
  PRECOMPILE <Eigen/Core> <opencv2/core.hpp> <opencv2/imgproc.hpp>
)
find_package(OpenCV REQUIRED COMPONENTS imgcodecs)
target_link_libraries(perception_tests PRIVATE opencv_imgcodecs)  # tag_view_data_test's PNGs

# Not a test: prints the visual defect mode's confusion matrix on a generated set
# (inspection_eval [objects] [first_seed] [views]); see docs/benchmarks.md.
add_executable(inspection_eval inspection_eval.cc)
target_link_libraries(inspection_eval PRIVATE conchrc::options conchrc::perception conchrc::twin)

# Not a test: writes a synthetic wrist-accelerometer dataset in the public format
# (har_synthetic_dataset OUT_DIR [seed] [model_trials] [test_trials]); see docs/benchmarks.md.
add_executable(har_synthetic_dataset har_synthetic_dataset.cc)
target_link_libraries(har_synthetic_dataset PRIVATE conchrc::options conchrc::perception)
