/// Fuzz target: a model card (MODEL_DIR/model.pt.json beside a fixed model.pt) as the learned
/// modules read it before loading weights: the card checks, then the goal-net or potential-net
/// config it holds, whose to_json reads back to the same config.
#include <beyond/learn/goal_net.hpp>
#include <beyond/learn/model_card.hpp>
#include <beyond/learn/potential_net.hpp>
#include "fuzz_common.hpp"

using namespace beyond;

namespace {

/// The fixed model.pt; the seed cards carry its sha256 (tests/fuzz/make_corpus.py).
constexpr std::string_view kWeights = "beyond fuzz weights\n";

template <class Config>
void read_config(const fs::path& dir, const std::string& kind) {
  const json card = read_model_card(dir, kind);
  const Config config = Config::from_json(card["config"], "model.pt.json");
  const json written = config.to_json();
  Config again;
  fuzz::require(fuzz::accepts([&] { again = Config::from_json(written, "round trip"); }),
                "an accepted config is written as one that reads back");
  fuzz::require(again.to_json() == written, "to_json(from_json(to_json(c))) == to_json(c)");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fs::path dir = fuzz::write_input("model/model.pt", kWeights).parent_path();
  fuzz::write_input("model/model.pt.json", fuzz::as_text(data, size));
  fuzz::accepts([&] { read_config<GoalNetConfig>(dir, "goal-net"); });
  fuzz::accepts([&] { read_config<PotentialNetConfig>(dir, "potential-net"); });
  return 0;
}
