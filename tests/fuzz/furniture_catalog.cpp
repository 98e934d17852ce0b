/// Fuzz target: a Sweet Home 3D furniture catalogue (`beyond furniture --catalogue`): the input's
/// bytes as a .sh3f archive (libzip, our properties reader, assimp reading its first models
/// through the archive), and as properties text on their own.
#include "fuzz_common.hpp"

#include <beyond/scene/furniture.hpp>

#include <cmath>

using namespace beyond;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(fuzz::as_text(data, size));
  (void)fuzz::accepts([&] { (void)parse_properties(bytes, "fuzz.properties"); });
  const fs::path file = fuzz::write_input("catalogue.sh3f", bytes);
  FurnitureCatalog cat;
  if (!fuzz::accepts([&] { cat = FurnitureCatalog::read(file); })) return 0;
  fuzz::require(cat.content_hash.size() == 16, "a catalogue has its hash");
  size_t tried = 0;
  for (const FurnitureEntry& e : cat.entries) {
    fuzz::require(e.width > 0 && e.depth > 0 && e.height > 0, "an entry has a positive size");
    if (tried++ >= 2) continue;  // assimp on the first two models only: the target stays fast
    Scene s;
    if (!fuzz::accepts([&] { s = cat.load_model(e); })) continue;
    fuzz::require(!s.triangles.empty(), "a loaded model has triangles");
    for (const Vec3f& p : s.positions) fuzz::require(p.allFinite(), "finite positions");
  }
  return 0;
}
