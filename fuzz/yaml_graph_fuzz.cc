// Fuzz target: the project's graph YAML (planning/yaml_format.h) as `conchrc graph check` loads
// it: LoadModel on a .yaml file, then the engine over the model. Seeds: fuzz/corpus/yaml_graph.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "fuzz/fuzz_input.h"
#include "planning/engine.h"
#include "planning/yaml_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = conchrc::fuzz::WriteInput(data, size, "graph.yaml");
  CONCHRC_FUZZ_REJECTS_BAD_INPUT({
    const conchrc::planning::Engine engine(std::make_shared<const conchrc::planning::Model>(
        conchrc::planning::LoadModel(path.string())));
    static_cast<void>(engine.remaining_cost());
  });
  return 0;
}
