# Bridge configuration for the paper's cell (issue 14): the twin's robots, the operator's watch and
# the tracked bodies against the real cell's ROS 1 interfaces. Read by `conchrc serve-ros` and
# `conchrc bridge` (bridge/bridge_config.h lists every key, its default and its valid values).
# Topic names are the real robots' (Baxter SDK, youbot_driver_ros_interface); relative names
# resolve in the node's namespace, as the youBot driver's do. Units: s, Hz, rad, m.

control_rate: 100        # Hz, the bridge re-sends velocity commands at this rate
joint_state_rate: 100    # Hz, serve-ros publishes joint states, gripper states and odom
real_time_factor: 1.0    # serve-ros: simulated seconds per wall second
clock_rate: 100          # serve-ros: /clock messages per simulated second
watchdog_age: 0.1        # s, joint states older than this stop every robot
command_timeout: 0.2     # s, serve-ros stops a joint whose velocity command is not renewed
divergence_bound: 0.05   # rad or m, measured vs predicted one control period ahead
divergence_time: 0.5     # s the error must stay above the bound before it is an event

limits:                  # the paper's caps
  arm_joint_velocity: 0.6      # rad/s, every arm joint of both robots
  base_linear_velocity: 0.4    # m/s
  base_angular_velocity: 0.3   # rad/s
  head_pan_velocity: 0.6       # rad/s at speed_ratio 1

baxter:
  left_joint_command: /robot/limb/left/joint_command      # baxter_core_msgs/JointCommand
  right_joint_command: /robot/limb/right/joint_command
  joint_states: /robot/joint_states                        # sensor_msgs/JointState
  left_gripper_command: /robot/end_effector/left_gripper/command    # EndEffectorCommand
  right_gripper_command: /robot/end_effector/right_gripper/command
  left_gripper_state: /robot/end_effector/left_gripper/state        # EndEffectorState
  right_gripper_state: /robot/end_effector/right_gripper/state
  head_pan: /robot/head/command_head_pan                   # HeadPanCommand
  head_camera: /cameras/head_camera/image                  # sensor_msgs/Image
  enable: /robot/set_super_enable                          # std_msgs/Bool
  state: /robot/state                                      # baxter_core_msgs/AssemblyState
  enable_timeout: 5        # s wall: the bridge's enable must read back as enabled by then
  gripper_id: 65538        # the electric gripper
  camera: head_camera      # the twin camera published as the head camera
  camera_width: 800        # the vendor simulator's 800x800 at 30 Hz
  camera_height: 800
  camera_rate: 30
  joints:                  # twin joint: Baxter joint
    left_s0: left_s0
    left_s1: left_s1
    left_e0: left_e0
    left_e1: left_e1
    left_w0: left_w0
    left_w1: left_w1
    left_w2: left_w2
    right_s0: right_s0
    right_s1: right_s1
    right_e0: right_e0
    right_e1: right_e1
    right_w0: right_w0
    right_w1: right_w1
    right_w2: right_w2
    head_pan: head_pan
    left_gripper_l_finger_joint: left_gripper_l_finger_joint
    left_gripper_r_finger_joint: left_gripper_r_finger_joint
    right_gripper_l_finger_joint: right_gripper_l_finger_joint
    right_gripper_r_finger_joint: right_gripper_r_finger_joint

youbot:
  cmd_vel: cmd_vel                         # geometry_msgs/Twist
  odom: odom                               # nav_msgs/Odometry
  joint_states: joint_states               # sensor_msgs/JointState
  arm_position_command: arm_1/arm_controller/position_command      # brics_actuator/JointPositions
  arm_velocity_command: arm_1/arm_controller/velocity_command      # brics_actuator/JointVelocities
  gripper_position_command: arm_1/gripper_controller/position_command
  position_unit: rad
  velocity_unit: s^-1 rad
  gripper_unit: m
  gripper_max: 0.0115      # m per finger
  odom_frame: odom
  base_frame: base_footprint
  base_x: base_x           # the twin's planar base joints (cmd_vel in, odom out)
  base_y: base_y
  base_theta: base_theta
  joints:                  # twin joint: youBot joint
    arm_joint_1: arm_joint_1
    arm_joint_2: arm_joint_2
    arm_joint_3: arm_joint_3
    arm_joint_4: arm_joint_4
    arm_joint_5: arm_joint_5
    gripper_finger_joint_l: gripper_finger_joint_l
    gripper_finger_joint_r: gripper_finger_joint_r

motion_capture:            # geometry_msgs/PoseStamped on <prefix>/<body>/<suffix>
  topic_prefix: /vrpn_client_node
  topic_suffix: pose
  frame_id: world
  rate: 100
  bodies:                  # motion-capture body: twin body
    object_0: object_0
    object_1: object_1
    object_2: object_2
    object_3: object_3
    faulty_box: faulty_box
    non_faulty_box: non_faulty_box

operator_imu:
  topic: /watch/imu        # sensor_msgs/Imu of the operator's smartwatch
  frame_id: watch
