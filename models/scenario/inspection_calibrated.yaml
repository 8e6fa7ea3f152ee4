# The inspection scenario with its timing fitted to the paper's Table I (the real cell's five
# runs, models/calibration/paper_table1.yaml) by `conchrc calibrate` (docs/calibration.md, "The
# fit with the dwells"): models/scenario/inspection.yaml, what `conchrc run` plays without
# --scenario, with five keys changed (a copy of the whole file, because a key left out takes
# app/scenario/scenario_config.h's default, which is not always the file's: operator.deviation is
# 0 there, 0.05 here):
#   inspection.min_views 1 -> 6 (every view taken, as the paper's rotation before the camera; set)
#   timing.youbot_speed 1.0 -> 0.563 (the youBot's speed where every measured run completed; held)
#   timing.view_settle 0.2 -> 2.0, timing.youbot_gripper_dwell 0 -> 4.0, timing.base_settle
#   0 -> 1.5 (fitted, each within its physical bound)
# Baxter's speed and the operator's pace stay the defaults': slower or quicker, Baxter's
# `approach object` fails more often and the cell stops completing. Use it:
#   build/app/conchrc run --scenario models/scenario/inspection_calibrated.yaml --runs 5 --jobs 2
# On seeds 4-8, not fitted on: 5 of 5 completed; the collaboration (youBot + human actions) in
# the paper's band, Baxter's and the youBot's rows short of theirs, the human row far above its
# 39 s. Figures: docs/calibration.md and docs/benchmarks.md, "Calibration with the dwells".

mode: concurrent                 # concurrent | sequential (the FlexHRC-equivalent single graph)
cell: ../cell/inspection_cell.yaml
graph: ../graphs/inspection.yaml
sequential_graph: ../graphs/inspection_sequential.yaml
har_models: ../har/gestures.txt  # trained from the twin operator's trials (see models/README.md)
control_period: 0.01             # planners and controllers tick every 10 ms of simulated time
max_time: 3600                   # a run that has not finished by then ends as stalled
stall_time: 300                  # so does one that makes no progress for this long

faults:                          # probabilities per attempt; each fault is detected and recovered
  youbot_grasp_failure: 0.1      # the paper's youBot sometimes failed to grasp...
  youbot_drop: 0.05              # ...or dropped the object before the hand-over
  baxter_grasp_failure: 0.0      # Baxter's fingers miss the object on the table (the operator steps in)
  sloppy_gesture: 0.05           # a gesture too small to be recognised: the operator repeats it
  misclassification: 0.0         # a wrong inspection answer

gestures:
  attempts: 4                    # repeats before a gesture action fails
  recognition_window: 1.5        # [s] after the gesture within which HAR must recognise it

inspection:
  camera: inspection_camera
  width: 640
  height: 480
  views: 6                       # views while the right arm rotates the object
  min_confidence: 0.7            # below: na, the object goes to the operator
  min_views: 6                   # calibrated (default 1): every view, as the paper's rotation
  save_views: ""                 # a folder: every view and its object mask written there as PNG

operator:
  reaction_median: 0.5           # [s]
  walk_speed: 1.3                # [m/s] comfortable adult gait (docs/operator.md)
  deviation: 0.05                # probability of not following a suggestion at once
  pace: 1.0                      # median pace factor on the operator's motion durations, 0.7 .. 1.4

timing:                          # the robots' timing; `conchrc calibrate` fits the speeds (docs/calibration.md)
  baxter_speed: 1.0              # fraction of the paper's 0.6 rad/s Baxter's arms cruise at, 0.5 .. 1
  youbot_speed: 0.563            # calibrated (default 1.0): the youBot's arm and base (0.6 rad/s, 0.4 m/s, 0.3 rad/s)
  gripper_settle: 0.05           # [s] fingers still before an open or close is done, 0 .. 2
  view_settle: 2.0               # calibrated (default 0.2): [s] the arm still before each inspection view, 0.05 .. 2
  youbot_gripper_dwell: 4.0      # calibrated (default 0): [s] the youBot's fingers held after a close or hand-over open, 0 .. 4
  base_settle: 1.5               # calibrated (default 0): [s] the youBot's base held at its goal after a move, 0 .. 3

scene:                           # the motion-capture stand-in (paper: 8 OptiTrack Flex 13 cameras)
  # The robots' actions are grounded in these observations of the objects and boxes, never in
  # the simulation's exact poses (docs/scenario.md, "Scene perception").
  position_noise: 0.0005         # [m] sd per axis, 0 .. 0.1 (sub-millimetre, as OptiTrack; 2 mm stalls the default run)
  orientation_noise: 0.01        # [rad] sd per axis of the rotation vector, 0 .. 0.5 (turns an object's heading)
  dropout: 0.0                   # probability that one pose's sample is dropped (occluded), 0 .. 1
  rate: 120                      # [Hz] samples on simulated time, 1 .. 1000 and at most the physics rate
  max_age: 0.25                  # [s] oldest observation an action is grounded in, at least 1 / rate
  max_wait: 2.0                  # [s] an action whose poses are older waits this long for a sample, then fails
  average: 0.25                  # [s] longest window of the average of a pose at rest, 0 .. 1 (0: the latest sample)
