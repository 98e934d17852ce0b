// Adds lib/learn/presets/*.json (embedded at build time) to the built-in pipeline presets.
#include <beyond/agents/agent.hpp>

#include <string>
#include <utility>
#include <vector>

namespace beyond {

const std::vector<std::pair<std::string, std::string>>& learn_preset_sources();

namespace {

[[maybe_unused]] const bool kAdded = [] {
  for (const auto& [name, text] : learn_preset_sources()) add_builtin_preset(name, text);
  return true;
}();

}  // namespace

}  // namespace beyond
