limits:
  arm_joint_velocity: .nan
