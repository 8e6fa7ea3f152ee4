find_package(yaml-cpp REQUIRED)

# The AND/OR graph engine: no dependency on anything else of the project (usable on its own).
add_library(conchrc_planning
  model.cc
  model_builder.cc
  model_validation.cc
  model_links.cc
  spec_validation.cc
  engine.cc
  engine_costs.cc
  cost_units.cc
  name_index.cc
  name_arena.cc
  huge_page_allocator.cc
  scratch_arena.cc
  traversal.cc
  cost_forest.cc
  slack_tree.cc
  graph_source.cc
  text_format.cc
  yaml_format.cc
  events.cc
  dot.cc
  generator.cc
  task_planner.cc
)
add_library(conchrc::planning ALIAS conchrc_planning)
target_link_libraries(conchrc_planning PUBLIC conchrc::options PRIVATE yaml-cpp)
conchrc_precompile(conchrc_planning <optional> <span> <string_view> <unordered_map>)
