#pragma once
/// @file Objects from a scene's own node names, for meshes that come without a semantic sidecar
/// (IFC exports, Sweet Home 3D, artist-made glb). Every element of such a model is a named node
/// (`IfcFurnishingElement_Doppelbett_3CF666a3P6svf9FiTvqQHX`, `M_Sofa`); a table of name rules
/// (data: lib/scene/data/name_patterns.json, extendable by the user) says what each one is.
#include <beyond/core/io.hpp>
#include <beyond/scene/scene.hpp>

#include <string>
#include <vector>

namespace beyond {

/// What a node name says an element is.
enum class NameKind {
  Object,     ///< an object of `category` (a goal class or a distractor, by the category table)
  Structure,  ///< walls, slabs, windows, stairs: object id 0
  Door,       ///< a door leaf: structure, which `--doors open` may remove
  Ignore,     ///< not part of the walkable or visible building (terrain, voids, room volumes)
  Unmatched,  ///< no rule matched: structure
};

const char* to_string(NameKind kind);

/// A node name split into its parts. IFC exporters (ArchiCAD, assimp's IFC reader) name nodes
/// `<IfcClass>_<element name>_<22-character GUID>`; other names are all element.
struct NodeName {
  std::string ifc_class;  ///< e.g. "IfcFurnishingElement"; empty when the name has none
  std::string element;    ///< e.g. "Doppelbett"
};
NodeName parse_node_name(const std::string& name);

/// The text a rule compares against: lower case, accents folded (ä -> ae, ö -> oe, ü -> ue,
/// ß -> ss, other Latin-1 accents dropped: é -> e, ã -> a, ç -> c).
std::string fold_name(const std::string& text);

/// The words of an element name: split at anything not a letter or digit and where lower case
/// turns upper (`M_BedStandard` -> m, bed, standard), then folded.
std::vector<std::string> name_words(const std::string& element);

/// True for a node name that says nothing of its own: empty, only dots or spaces, assimp's
/// `IfcMappedItem`, or an IFC relation node (`$RelAggregates`). Its meshes belong to the nearest
/// ancestor whose name is not anonymous.
bool is_anonymous_node_name(const std::string& name);

/// The outcome of classifying one name, with the rule that decided it (for scene-stats
/// --explain).
struct NameMatch {
  NameKind kind = NameKind::Unmatched;
  std::string category;  ///< for Object
  std::string rule;      ///< e.g. `contains "bett"` (source: builtin or the user's file), or ""
};

class NamePatternTable {
 public:
  /// The built-in table (lib/scene/data/name_patterns.json, compiled in).
  static const NamePatternTable& builtin();
  /// A table from a `beyond-name-patterns/1` file; errors name the file and the rule.
  static NamePatternTable from_json_file(const fs::path& path);
  static NamePatternTable from_json(const json& j, const std::string& source);

  /// This table's rules, then `fallback`'s: the user's rules win over the built-in ones.
  NamePatternTable then(const NamePatternTable& fallback) const;

  NameMatch classify(const std::string& node_name) const;
  size_t size() const { return rules_.size(); }

 private:
  struct Rule {
    enum class On { IfcClass, Word, Contains } on = On::Contains;
    std::string text;     ///< folded (IfcClass: lower case)
    std::string written;  ///< as the file has it, for the rule's description
    NameKind kind = NameKind::Object;
    std::string category;
    std::string source;  ///< file the rule came from
  };
  std::vector<Rule> rules_;
};

/// One element of a sidecar-less scene as objects_from_names saw it.
struct NamedElement {
  std::string node;  ///< the node name the triangles belong to
  NameMatch match;
  int object_id = 0;  ///< 0 unless match.kind is Object
  size_t triangles = 0;
};

/// Gives a geometry-only scene (load_mesh_assimp) its objects from the element name of each
/// triangle: one object per distinct element name the table calls an Object, its category the
/// rule's, ids from 1 in order of first triangle. Other triangles stay structure (id 0). Returns
/// every element, in order of first triangle.
std::vector<NamedElement> objects_from_names(Scene& scene,
                                             const std::vector<std::string>& element_names,
                                             const std::vector<int32_t>& triangle_element,
                                             const NamePatternTable& table);

}  // namespace beyond
