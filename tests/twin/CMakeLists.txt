conchrc_add_test(twin_tests
  SOURCES
    mujoco_handles_test.cc
    urdf_to_mjcf_test.cc
    cell_config_test.cc
    cell_test.cc
    cell_render_test.cc
    tag_texture_test.cc
    surface_texture_test.cc
    egl_context_test.cc
    offscreen_renderer_test.cc
    video_writer_test.cc
    operator_model_test.cc
    operator_motion_test.cc
    operator_route_test.cc
    scene_observer_test.cc
    ../control/allocation_counter.cc
  LIBS conchrc::twin conchrc::perception)
