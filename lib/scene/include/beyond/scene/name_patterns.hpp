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
  Door,       ///< a door leaf: structure, left out or filled by LoadOptions::doors (DoorMode)
  Ignore,     ///< terrain, voids, room volumes: left out of the scene (LoadOptions::drop_ignored)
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

/// The words of an element name: split at anything not a letter or digit (Latin-1 signs,
/// no-break spaces and general punctuation such as dashes and the ellipsis included), where lower
/// case turns upper and between letters and digits (`M_BedStandard01` -> m, bed, standard, 01),
/// then folded.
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

/// The rules, in three tiers:
///  1. `ifc_class` rules (not marked fallback) decide first, in order: a wall is a wall whatever
///     its name says;
///  2. then the name rules (`word`, `suffix`, `contains`), all tried: the match that ends latest
///     in the name wins, as English and German put the head noun last (`Floor_Lamp` is a lamp,
///     `Waschtisch` a wash basin by its own rule, `Tischlampe` a lamp); on a tie the longer match,
///     then the earlier rule;
///  3. then the `ifc_class` rules marked fallback, in order (unknown furniture is a distractor).
/// A user's table put before the built-in one (`then`) comes first in tiers 1 and 3 and wins exact
/// ties in tier 2; a longer built-in match is more specific and still wins over a shorter one of
/// the user's (a user's `tisch` leaves `Buerotisch` a desk; `buerotisch` overrides it).
class NamePatternTable {
 public:
  /// The built-in table (lib/scene/data/name_patterns.json, compiled in).
  static const NamePatternTable& builtin();
  /// A table from a `beyond-name-patterns/1` file; errors name the file and the rule.
  static NamePatternTable from_json_file(const fs::path& path);
  static NamePatternTable from_json(const json& j, const std::string& source);

  /// This table's rules, then `fallback`'s: the user's rules win over the built-in ones.
  NamePatternTable then(const NamePatternTable& fallback) const;
  /// The table of a run given `--name-patterns FILE`: FILE's rules, then the built-in ones; the
  /// built-in table alone when `file` is empty.
  static NamePatternTable user_then_builtin(const fs::path& file);

  NameMatch classify(const std::string& node_name) const;
  size_t size() const { return rules_.size(); }

 private:
  struct Rule {
    /// ifc_class: the IFC class; word: a whole word; suffix: the end of a word, or of words run
    /// together (German compounds: Doppel-bett, Kuehl + Schrank); contains: part of a word, or
    /// whole consecutive words run together (`vaso sanitario`).
    enum class On { IfcClass, Word, Suffix, Contains } on = On::Contains;
    std::string text;     ///< folded, without spaces (IfcClass: lower case)
    std::string written;  ///< as the file has it, for the rule's description
    NameKind kind = NameKind::Object;
    std::string category;
    bool fallback = false;  ///< ifc_class rules only: tier 3
    std::string source;     ///< file the rule came from
  };
  std::vector<Rule> rules_;
};

/// One element of a sidecar-less scene as objects_from_names saw it.
struct NamedElement {
  std::string node;  ///< the node name the triangles belong to
  NameMatch match;
  std::string from_ancestor;  ///< the ancestor node whose match it took, when its own matched none
  int object_id = 0;          ///< 0 unless match.kind is Object
  size_t triangles = 0;
};

/// Gives a geometry-only scene (load_mesh_assimp) its objects from the element of each triangle.
/// An element whose own name matches no rule takes the match of its nearest ancestor that is an
/// Object (`element_parent`, -1 at the top; empty: no ancestry), so the parts of a named chair
/// (`Chair_1` > `Object_4`, `Leg.001`) are that chair. One object per element, or per ancestor so
/// taken, that is an Object; its category the rule's; ids from 1 in order of first triangle.
/// Other triangles stay structure (id 0). Returns every element that has triangles, in order of
/// first triangle; triangle_kind (optional) receives each triangle's kind.
std::vector<NamedElement> objects_from_names(Scene& scene,
                                             const std::vector<std::string>& element_names,
                                             const std::vector<int32_t>& element_parent,
                                             const std::vector<int32_t>& triangle_element,
                                             const NamePatternTable& table,
                                             std::vector<NameKind>* triangle_kind = nullptr);

}  // namespace beyond
