find_package(mujoco REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs objdetect videoio)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)

# The physical cell: URDF/cell assembly into MuJoCo, the physics loop, off-screen rendering.
add_library(conchrc_twin
  mujoco_handles.cc
  mujoco_hooks.cc
  egl_context.cc
  offscreen_renderer.cc
  pixel_readback.cc
  video_writer.cc
  urdf_to_mjcf.cc
  cell_config.cc
  cell_controllers.cc
  cell_places.cc
  operator_body.cc
  cell_assembly.cc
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
  PRIVATE conchrc::perception ${urdfdom_LIBRARIES} PkgConfig::EGL)
target_include_directories(conchrc_twin SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(conchrc_twin PRIVATE CONCHRC_DEFAULT_MODELS_DIR="${CONCHRC_MODELS_DIR}")
