/// Fuzz target: a name-pattern file (`beyond scene-stats --name-patterns`), then node names
/// classified with it: fixed real ones (IFC, glb, accented) and the input's own bytes.
#include "fuzz_common.hpp"

#include <beyond/scene/name_patterns.hpp>

using namespace beyond;

namespace {
const char* const kNames[] = {
    "IfcFurnishingElement_Doppelbett_3CF666a3P6svf9FiTvqQHX",
    "IfcFurnishingElement_Kuechenschra..._2pk5$TMeTAfP$Cf$5S2PfR",
    "IfcDoor_Innentuer-2_0pGAjlJMP3ifYPATVF5xAR",
    "IfcSite_Gel\xC3\xA4nde_1Qvf0xqDT4HXo8jI81mHB$",
    "M_Bed-Standard",
    "K\xC3\xBChlschrank",
    "Vaso_Sanitario",
    "IfcMappedItem",
    "",
    "\xC3",
};

void check(const NamePatternTable& t, const std::string& name) {
  const NameMatch m = t.classify(name);
  fuzz::require(m.kind != NameKind::Object || !m.category.empty(), "an object has a category");
  fuzz::require((m.kind == NameKind::Unmatched) == m.rule.empty(), "a match names its rule");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(fuzz::as_text(data, size));
  check(NamePatternTable::builtin(), bytes);  // any bytes as a node name
  (void)name_words(bytes);
  (void)parse_node_name(bytes);
  const fs::path file = fuzz::write_input("name_patterns.json", bytes);
  NamePatternTable table;
  if (!fuzz::accepts([&] {
        table = NamePatternTable::from_json_file(file).then(NamePatternTable::builtin());
      }))
    return 0;
  for (const char* name : kNames) check(table, name);
  check(table, bytes);
  return 0;
}
