find_package(mujoco REQUIRED)

# Controllers that run inside the physics loop: they read and write mjData on simulated time
# and know nothing of the planner or the twin.
add_library(conchrc_control
  attachment.cc
  base_controller.cc
  command_limiter.cc
  controller.cc
  controller_manager.cc
  divergence_monitor.cc
  execution_manager.cc
  execution_grounding.cc
  execution_steps.cc
  finger_contact.cc
  forecast_worker.cc
  gripper_controller.cc
  hardware_interface.cc
  kinematics_scratch.cc
  knowledge.cc
  mirror_hardware.cc
  predictor.cc
  resolved_rate.cc
  robot_action.cc
  servo_group.cc
  site_kinematics.cc
  state_validator.cc
  state_watchdog.cc
  velocity_limits.cc
)
add_library(conchrc::control ALIAS conchrc_control)
target_link_libraries(conchrc_control PUBLIC conchrc::options mujoco::mujoco Eigen3::Eigen)
find_package(Threads REQUIRED)  # forecast_worker's thread
target_link_libraries(conchrc_control PRIVATE Threads::Threads)
target_compile_features(conchrc_control PUBLIC cxx_std_20)
conchrc_precompile(conchrc_control <mujoco/mujoco.h> <Eigen/Core> <Eigen/Geometry>)
