# objdetect: QR encoding for the inspection tests and benchmark (PNG I/O, imgcodecs, is linked by
# the tests that read PNG files: it costs 44 MB of resident memory at load, issue 19)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc objdetect)
pkg_check_modules(zbar REQUIRED IMPORTED_TARGET zbar)

# Perception layer: takes images and IMU samples, never the twin (the same code runs on a real
# camera and smartwatch in bridge mode).
add_library(conchrc_perception
  # human activity recognition (wrist accelerometer, GMM/GMR)
  signal_filter.cc
  gmm.cc
  gmr.cc
  gesture_model.cc
  gesture_decision.cc
  gesture_classifier.cc
  accel_dataset.cc
  har_evaluation.cc
  # product defect detection (QR tags with zbar, visual defect mode)
  qr_decoder.cc
  cylinder_unwrap.cc
  visual_defect_classifier.cc
  inspection_label.cc
  defect_inspector.cc
  # scene perception (motion-capture-like poses for the knowledge base)
  scene_perception.cc
  static_pose_filter.cc
  # every output file written all or nothing (also used by twin and app)
  output_file.cc
)
add_library(conchrc::perception ALIAS conchrc_perception)
target_link_libraries(conchrc_perception
  PUBLIC conchrc::options Eigen3::Eigen ${OpenCV_LIBS} PkgConfig::zbar)
target_include_directories(conchrc_perception SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
conchrc_precompile(conchrc_perception <Eigen/Core> <opencv2/core.hpp> <opencv2/imgproc.hpp>)
