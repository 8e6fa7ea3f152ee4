# The defect-inspection cell of the ConcHRC paper (Section V), as the twin builds it.
# Frames: world x from Baxter towards the table, z up, origin on the floor under Baxter's torso.
# Units: metres, radians, kilograms, seconds. Every key is optional; a missing key takes the
# default documented in twin/cell_config.h. Unknown keys are errors.

timestep: 0.005          # physics step [s], 0.0001 .. 0.01

robots:
  - name: baxter
    urdf: ../baxter/baxter.urdf
    # The simulator spawns Baxter's base (= torso frame) 0.93 m above the floor (robot-facts.md).
    position: [0, 0, 0.93]
    yaw: 0
    armature: 0.05       # rotor inertia per joint; keeps the stiff servos stable at 2 and 5 ms
    gravity_compensation: true   # Baxter's firmware compensates gravity; so does the twin
    servo_gains:         # position servos; first matching regex wins
      - {match: "_(s0|s1|e0|e1)$", kp: 1500, kv: 80}
      - {match: "_(w0|w1|w2)$", kp: 400, kv: 15}
      - {match: "finger", kp: 400, kv: 10}
      - {match: "head_pan", kp: 50, kv: 5}
    home:                # the neutral pose of robot-facts.md, both arms
      left_s1: -0.55
      left_e1: 0.75
      left_w1: 1.26
      right_s1: -0.55
      right_e1: 0.75
      right_w1: 1.26
    sites:               # end-effector sites for the resolved-rate controllers
      left_gripper_site: left_gripper
      right_gripper_site: right_gripper
    controllers:         # what each agent's controllers drive (servos are named as their joints)
      baxter_left:
        joints: [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2]
        site: left_gripper_site
        fingers: [left_gripper_l_finger_joint, left_gripper_r_finger_joint]
        finger_bodies: [left_gripper_l_finger, left_gripper_r_finger]
        finger_open: 0.020833    # m, each finger's travel (robot-facts.md)
        finger_closed: 0
      baxter_right:
        joints: [right_s0, right_s1, right_e0, right_e1, right_w0, right_w1, right_w2]
        site: right_gripper_site
        fingers: [right_gripper_l_finger_joint, right_gripper_r_finger_joint]
        finger_bodies: [right_gripper_l_finger, right_gripper_r_finger]
        finger_open: 0.020833
        finger_closed: 0

  - name: youbot
    urdf: ../youbot/youbot.urdf
    position: [2.2, 1.2, 0]
    yaw: 0
    armature: 0.01
    gravity_compensation: true
    servo_gains:
      - {match: "^base_(x|y)$", kp: 8000, kv: 1500}
      - {match: "^base_theta$", kp: 2000, kv: 300}
      - {match: "arm_joint_(1|2|3)$", kp: 300, kv: 15}
      - {match: "arm_joint_(4|5)$", kp: 60, kv: 3}
      - {match: "finger", kp: 200, kv: 5}
    home:                # the "candle" pose, arm straight up (robot-facts.md)
      arm_joint_1: 2.96706
      arm_joint_2: 1.13446
      arm_joint_3: -2.54818
      arm_joint_4: 1.78896
      arm_joint_5: 2.92343
    sites:
      youbot_gripper_site: gripper_tip
    controllers:
      youbot_arm:
        joints: [arm_joint_1, arm_joint_2, arm_joint_3, arm_joint_4, arm_joint_5]
        site: youbot_gripper_site
        fingers: [gripper_finger_joint_l, gripper_finger_joint_r]
        finger_bodies: [gripper_finger_link_l, gripper_finger_link_r]
        finger_open: 0.0115      # m (robot-facts.md)
        finger_closed: 0
      youbot_base:
        joints: [base_x, base_y, base_theta]   # slides along world x, y; hinge about z
        body: base_link

table:
  position: [0.85, 0, 0]   # centre of the footprint
  size: [0.5, 1.2, 0.75]   # depth, width, top height

boxes:
  # The faulty box is within the right arm's reach only, the non-faulty box within the left
  # arm's reach only: non-faulty objects need the arm-to-arm hand-over, as in the paper.
  - {name: faulty_box, position: [0.45, -0.78, 0], size: [0.3, 0.3, 0.6], rgba: [0.8, 0.2, 0.15, 1]}
  - {name: non_faulty_box, position: [0.45, 0.78, 0], size: [0.3, 0.3, 0.6], rgba: [0.2, 0.65, 0.25, 1]}

warehouse:                 # marked area on the floor where the youBot finds the objects
  center: [3.6, 2.4]
  size: [1.4, 1.0]

operator:
  position: [1.3, -0.12, 0]  # across the table from Baxter, 0.2 m from its edge, right hand at y 0.07
  yaw: 3.14159265358979    # facing Baxter
  height: 1.75

cameras:
  # Baxter's standard head camera is added from the URDF (head_camera link, 80 deg fov).
  # The paper's inspection camera: on Baxter's head, pointing down at where the right arm
  # presents the object.
  - {name: inspection_camera, body: head, position: [0.12, 0, 0.05], look_at: [0.62, -0.05, -0.72], fovy: 20, width: 640, height: 480}
  - {name: overview, body: world, position: [4.6, -3.2, 3.4], look_at: [1.6, 0.8, 0.4], fovy: 55, width: 1280, height: 720}
  - {name: table_top, body: world, position: [0.85, 0, 2.4], look_at: [0.85, 0.0001, 0.75], fovy: 50, width: 640, height: 480}

objects:
  count: 4
  labels: [FAULTY, NON_FAULTY, NA, NON_FAULTY]   # the paper's four tagged cylinders
  seed: 1                  # placement in the warehouse area
  radius: 0.02
  height: 0.10
  mass: 0.08
  min_separation: 0.25
  surface: tag             # tag: QR tags carry the label; visual: rendered defects (FAULTY) or none

# Where the robots and the operator meet and where objects are put, tuned for this layout (world
# frame, m, rad). Offsets "from the operator" are along world axes from operator.position, so
# these places follow the operator. Every key is required.
places:
  # Baxter's right arm presents an object to the left arm in front of its chest, where both arms
  # reach (the right presents from above, the left takes from its side).
  arm_handover: [0.72, 0.05, 1.0]
  # The youBot arm (arm_joint_1..5) up in the candle pose, carrying and handing over.
  youbot_carry_joints: [2.96706, 1.13446, -2.54818, 1.78896, 2.92343]
  youbot_handover_joints: [2.96706, 1.13446, -2.54818, 1.78896, 2.92343]
  # [dx, dy, yaw]. The youBot stops beside the table on the operator's left (seen from Baxter:
  # +y), facing -y, its arm towards the operator: its gripper (about 0.2 m ahead of the base's
  # centre in the candle pose) ends up in line with the operator's right shoulder (0.19 m to the
  # right of the body's centre) and 0.3 m in front of them. The operator turns left to take it.
  youbot_handover_from_operator: [0.19, 0.9, -1.5707963267948966]
  operator_at_youbot_from_operator: [0.0, 0.40, 1.5707963267948966]
  # Objects go down 8 cm short of the table's centre line, to Baxter's right of its centre:
  # Baxter's right arm grasps top-down up to x 0.82 at y 0 and -0.04, 0.84 at -0.08 and -0.12,
  # 0.86 from -0.16 to -0.32 (measured from its home posture, 2 cm steps), and a person puts an
  # object down a few centimetres from where they aim (the bridge's operator 1.7 cm beyond the
  # spot at x 0.80, y 0, which Baxter then failed to reach): each spot leaves 4 cm of room
  # outwards (tests/control/execution_manager_test.cc). The operator leans over from the other
  # side. Two spots, alternating, and a spare further to Baxter's right.
  table_setback: 0.08
  table_spots_y: [-0.04, -0.14]
  spare_table_spot_y: -0.24
  # Baxter's right gripper holds an object it cannot assess up over the table, towards the
  # operator's right hand (0.19 m to the right of their centre: +y when facing Baxter).
  hand_back_from_operator_y: 0.05
  hand_back_above_table: 0.25

render:
  offscreen_width: 1280
  offscreen_height: 960
