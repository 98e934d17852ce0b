/// Fuzz target: a threshold file (`beyond report --thresholds`, what CI gates on).
#include "fuzz_common.hpp"

#include <beyond/report/thresholds.hpp>

using namespace beyond;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path file = fuzz::write_input("thresholds.json", fuzz::as_text(data, size));
  fuzz::accepts([&] { read_thresholds(file); });
  return 0;
}
