/// Fuzz target: a Habitat ObjectNav/PointNav dataset file as plain JSON (the split layout's
/// {split}.json.gz or a content file, whichever read_dataset takes it for), then the write→read
/// round trip of what was accepted: dataset_to_json of the re-parsed document is the same
/// document.
#include "fuzz_common.hpp"

#include <beyond/task/habitat_io.hpp>

using namespace beyond;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path file = fuzz::write_input("val/val.json", fuzz::as_text(data, size));
  EpisodeDataset dataset;
  if (!fuzz::accepts([&] { dataset = read_dataset(file); })) return 0;
  const ordered_json written = dataset_to_json(dataset);
  EpisodeDataset again;
  fuzz::require(fuzz::accepts([&] { again = parse_dataset(written, "round trip"); }),
                "a dataset read from a file is written as one that reads back");
  fuzz::require(dataset_to_json(again) == written, "write(read(write(d))) == write(d)");
  return 0;
}
