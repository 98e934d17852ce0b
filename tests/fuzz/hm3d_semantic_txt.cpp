/// Fuzz target: the HM3D <scene>.semantic.txt reader (the header, then `id,RRGGBB,"category",
/// region` per object, as habitat-sim reads it). What it accepts keeps its promises: colours of
/// 24 bits and never black, unique ids >= 1, regions >= -1, categories not empty and UTF-8.
#include "fuzz_common.hpp"
#include "io_internal.hpp"  // lib/scene/src: io_detail::read_hm3d_semantic_txt

#include <beyond/core/json_util.hpp>

#include <set>

using namespace beyond;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path file = fuzz::write_input("scene.semantic.txt", fuzz::as_text(data, size));
  fuzz::accepts([&] {
    const auto table = io_detail::read_hm3d_semantic_txt(file);
    std::set<int> ids;
    for (const auto& [rgb, o] : table) {
      fuzz::require(rgb != 0 && rgb <= 0xffffffu, "a colour of 24 bits, not black");
      fuzz::require(o.id >= 1 && ids.insert(o.id).second, "unique object ids >= 1");
      fuzz::require(o.region >= -1, "a region >= -1");
      fuzz::require(!o.category.empty() && is_valid_utf8(o.category), "a UTF-8 category");
    }
  });
  return 0;
}
