find_package(mujoco REQUIRED)

# Controllers that run inside the physics loop: they read and write mjData on simulated time
# and know nothing of the planner or the twin.
add_library(conchrc_control
  attachment.cc
  base_controller.cc
  controller.cc
  controller_manager.cc
  execution_manager.cc
  finger_contact.cc
  gripper_controller.cc
  knowledge.cc
  predictor.cc
  resolved_rate.cc
  servo_group.cc
  site_kinematics.cc
  velocity_limits.cc
)
add_library(conchrc::control ALIAS conchrc_control)
target_link_libraries(conchrc_control PUBLIC conchrc::options mujoco::mujoco Eigen3::Eigen)
target_compile_features(conchrc_control PUBLIC cxx_std_20)
