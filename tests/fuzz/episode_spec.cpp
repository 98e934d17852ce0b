/// Fuzz target: an episode spec (`gen-episodes --spec`): read, validated, and its to_json read
/// back to the same spec.
#include "fuzz_common.hpp"

#include <beyond/episodes/spec.hpp>

using namespace beyond;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path file = fuzz::write_input("spec.json", fuzz::as_text(data, size));
  EpisodeSpec spec;
  if (!fuzz::accepts([&] {
        spec = EpisodeSpec::from_json_file(file);
        spec.validate(file.string());
      }))
    return 0;
  const json written = spec.to_json();
  EpisodeSpec again;
  fuzz::require(fuzz::accepts([&] {
                  again = EpisodeSpec::from_json(written, "round trip");
                  again.validate("round trip");
                }),
                "a spec that was accepted is written as one that reads back");
  fuzz::require(again.to_json() == written, "to_json(from_json(to_json(s))) == to_json(s)");
  return 0;
}
