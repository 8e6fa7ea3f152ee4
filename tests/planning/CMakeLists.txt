conchrc_add_test(planning_tests
  SOURCES
    model_test.cc
    graph_source_test.cc
    text_format_test.cc
    yaml_format_test.cc
    engine_test.cc
    cost_units_test.cc
    name_index_test.cc
    traversal_test.cc
    inspection_test.cc
    property_test.cc
    generator_test.cc
    events_test.cc
    task_planner_test.cc
  LIBS conchrc::planning
)
