# Perception tests: one executable, perception_tests.

# TEMPORARY, until the lead moves twin/tag_texture.cc and twin/surface_texture.cc into
# conchrc_twin: the twin's texture generators built here as a small library, so that the
# inspection tests can render their inputs (tagged and defective wooden cylinders) and the
# generators' own tests (tests/twin/*_texture_test.cc) run in twin_texture_tests.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs objdetect)
add_library(conchrc_twin_textures_tmp STATIC
  ${PROJECT_SOURCE_DIR}/twin/tag_texture.cc
  ${PROJECT_SOURCE_DIR}/twin/surface_texture.cc
)
target_link_libraries(conchrc_twin_textures_tmp PUBLIC conchrc::options ${OpenCV_LIBS})
target_include_directories(conchrc_twin_textures_tmp SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

conchrc_add_test(perception_tests
  SOURCES
    # product defect detection
    qr_decoder_test.cc
    defect_inspector_test.cc
    visual_defect_classifier_test.cc
    # human activity recognition
    signal_filter_test.cc
    gmm_test.cc
    gmr_test.cc
    gesture_model_test.cc
    gesture_classifier_test.cc
    accel_dataset_test.cc
    har_evaluation_test.cc
  LIBS conchrc::perception conchrc_twin_textures_tmp
)

# TEMPORARY (see above): the generators' own tests, until they move to tests/twin's executable.
conchrc_add_test(twin_texture_tests
  SOURCES
    ${PROJECT_SOURCE_DIR}/tests/twin/tag_texture_test.cc
    ${PROJECT_SOURCE_DIR}/tests/twin/surface_texture_test.cc
  LIBS conchrc_twin_textures_tmp conchrc::perception
)

# Not a test: prints the visual defect mode's confusion matrix on a generated set
# (inspection_eval [objects] [first_seed] [views]); see docs/benchmarks.md.
add_executable(inspection_eval inspection_eval.cc)
target_link_libraries(inspection_eval PRIVATE conchrc::options conchrc::perception
                      conchrc_twin_textures_tmp)

# Not a test: writes a synthetic wrist-accelerometer dataset in the public format
# (har_synthetic_dataset OUT_DIR [seed] [model_trials] [test_trials]); see docs/benchmarks.md.
add_executable(har_synthetic_dataset har_synthetic_dataset.cc)
target_link_libraries(har_synthetic_dataset PRIVATE conchrc::options conchrc::perception)
