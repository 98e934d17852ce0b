/// Fuzz target: a run folder as `beyond report` and `beyond eval --resume` read it: the input is
/// manifest.json, a line "#results", then results.jsonl (with no such line, the whole input is
/// results.jsonl beside a valid manifest).
#include "fuzz_common.hpp"

#include <beyond/report/results.hpp>

#include <algorithm>

using namespace beyond;

namespace {

constexpr std::string_view kManifest =
    R"({"fingerprint": {"pipeline": {"agent": "oracle"}, "episodes_hash": "x"}, )"
    R"("episodes": "episodes/demo/set0", "scenes_dir": "datasets"})";
constexpr std::string_view kSplit = "\n#results\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text = fuzz::as_text(data, size);
  const size_t at = text.find(kSplit);
  const std::string_view manifest = at == std::string_view::npos ? kManifest : text.substr(0, at);
  const std::string_view results =
      at == std::string_view::npos ? text : text.substr(at + kSplit.size());
  const fs::path run = fuzz::work_dir() / "run";
  fuzz::write_input("run/manifest.json", manifest);
  const fs::path results_file = fuzz::write_input("run/results.jsonl", results);

  fuzz::accepts([&] { read_result_records(results_file); });  // eval --resume
  fuzz::accepts([&] { load_runs({run}); });                   // report
  RunLoadOptions skip;
  skip.skip_bad_lines = true;
  fuzz::accepts([&] {
    const LoadedRuns loaded = load_runs({run}, skip);
    fuzz::require(loaded.records.size() + static_cast<size_t>(loaded.skipped_lines) <=
                      static_cast<size_t>(std::count(results.begin(), results.end(), '\n')) + 1,
                  "no more records than lines");
  });
  return 0;
}
