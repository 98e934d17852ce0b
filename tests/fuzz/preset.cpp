/// Fuzz target: a pipeline preset file (`eval --pipeline FILE.json`): parsed, its modules
/// resolved through the registry and the agent built with its parameters, as eval does before
/// the first episode. The external agent is parsed only: describing or building it starts its
/// command, which a harness must never run.
#include "fuzz_common.hpp"

#include <beyond/agents/agent.hpp>

using namespace beyond;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path file = fuzz::write_input("preset.json", fuzz::as_text(data, size));
  fuzz::accepts([&] {
    const PipelinePreset preset = resolve_pipeline(file.string());
    if (preset.agent == "external") return;  // describing or building it would start a command
    describe_pipeline(preset);
    make_agent(preset);
  });
  return 0;
}
