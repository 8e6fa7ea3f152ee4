control_rate: 50
watchdog_age: 0.2
divergence_time: 0
baxter:
  joints: {left_s0: left_s0, right_s0: right_s0}
  camera_width: 16
  camera_height: 4096
youbot:
  cmd_vel: /youbot/cmd_vel
  gripper_max: 0.1
motion_capture:
  topic_prefix: ~mocap
  topic_suffix: pose
  bodies: {cyl_a: object_0, cyl_b: object_1}
operator_imu: {topic: watch/imu, frame_id: watch}
