find_package(mujoco REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc objdetect)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)

# The physical cell: URDF/cell assembly into MuJoCo, the physics loop, off-screen rendering.
add_library(conchrc_twin
  mujoco_handles.cc
  mujoco_hooks.cc
  egl_context.cc
  offscreen_renderer.cc
  render_model.cc
  texture_residency.cc
  pixel_readback.cc
  urdf_to_mjcf.cc
  cell_config.cc
  cell_controllers.cc
  cell_places.cc
  operator_body.cc
  cell_assembly.cc
  warehouse_layout.cc
  cell_textures.cc
  cell.cc
  physics_loop.cc
  tag_texture.cc
  surface_texture.cc
  operator_model.cc
  operator_motion.cc
  operator_route.cc
  operator_reach.cc
  operator_welds.cc
  operator_plan.cc
  operator_behaviours.cc
  imu_sampler.cc
  scene_observer.cc
)
add_library(conchrc::twin ALIAS conchrc_twin)
# perception is private: the twin's headers use only its plain sample types (imu_trial.h,
# scene_perception.h's poses); the evaluation harness that needs the rest lives in app/evaluation.
target_link_libraries(conchrc_twin
  PUBLIC conchrc::options conchrc::control mujoco::mujoco Eigen3::Eigen ${OpenCV_LIBS}
  PUBLIC yaml-cpp
  PRIVATE conchrc::perception ${urdfdom_LIBRARIES} PkgConfig::EGL PNG::PNG)
target_include_directories(conchrc_twin SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(conchrc_twin PRIVATE CONCHRC_DEFAULT_MODELS_DIR="${CONCHRC_MODELS_DIR}")

# twin/video_writer (MJPG, mp4v, PNG frames through OpenCV's videoio and imgcodecs): its own
# library, so that nothing linking conchrc::twin loads those two and their codec libraries (about
# 60 MB of resident memory at start, issue 19); `conchrc run --video` records through app/video.
find_package(OpenCV REQUIRED COMPONENTS imgcodecs videoio)
add_library(conchrc_twin_video video_writer.cc)
add_library(conchrc::twin_video ALIAS conchrc_twin_video)
target_link_libraries(conchrc_twin_video
  PUBLIC conchrc::twin opencv_imgcodecs opencv_videoio)
conchrc_precompile(conchrc_twin <mujoco/mujoco.h> <Eigen/Core> <Eigen/Geometry>
                   <opencv2/core.hpp> <yaml-cpp/yaml.h>)
