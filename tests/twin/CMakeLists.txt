conchrc_add_test(twin_tests
  SOURCES
    mujoco_handles_test.cc
  LIBS conchrc::twin)
