/// Fuzz target: the bytes of a Habitat dataset file as they are on disk ({split}.json.gz,
/// gzip-compressed or plain: read_maybe_gz decides by the magic bytes), so corrupt, truncated
/// and concatenated gzip streams reach the reader. Seeds are real compressed files.
#include "fuzz_common.hpp"

#include <beyond/task/habitat_io.hpp>

using namespace beyond;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path file = fuzz::write_input("val_mini/val_mini.json.gz", fuzz::as_text(data, size));
  EpisodeDataset dataset;
  if (!fuzz::accepts([&] { dataset = read_dataset(file); })) return 0;
  fuzz::require(fuzz::accepts([&] { parse_dataset(dataset_to_json(dataset), "round trip"); }),
                "a dataset read from a file is written as one that reads back");
  return 0;
}
