conchrc_add_test(scenario_tests
  SOURCES
    scenario_config_test.cc
    scenario_test.cc
    action_table_test.cc
    operator_timing_test.cc
    run_audit_test.cc
    simulated_operator_test.cc
    scene_average_test.cc
  LIBS conchrc::scenario
  PRECOMPILE <nlohmann/json.hpp> <mujoco/mujoco.h> <Eigen/Core>
)
