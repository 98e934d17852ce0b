#pragma once
/// @file Sweet Home 3D furniture catalogues: real, artist-made furniture models for the generated
/// houses (issue 11). A catalogue (`.sh3f`) is a zip archive holding
/// PluginFurnitureCatalog.properties (Java properties, ISO-8859-1: `name#N`, `model#N`,
/// `width#N` ... per entry N) and the models, each an OBJ with its MTL and textures in a folder of
/// its own. Debian's `sweethome3d-furniture` installs five in /usr/share/sweethome3d/furniture
/// (Blend Swap CC-0 and CC-BY, Kator Legaz, Reallusion, Scopia: 820 models); each entry keeps its
/// creator and its catalogue's licence, so a house's manifest can credit every model it uses.
///
/// Reading uses libzip; models are read by assimp straight from the archive (an assimp IOSystem
/// over the zip: no temporary files), then rotated by the entry's modelRotation and scaled to the
/// catalogue's stated size, as Sweet Home 3D itself places them. What each entry is comes from
/// its name through the name-pattern table (name_patterns.hpp) that classifies the nodes of
/// models without a sidecar: `Toilets unit` is a toilet, `TV stand` a stand, `Large fridge` a
/// refrigerator.
///
/// Example:
///   for (const fs::path& f : list_furniture_catalogues(default_furniture_dir())) {
///     const FurnitureCatalog cat = FurnitureCatalog::read(f);
///     for (const FurnitureEntry& e : cat.entries)
///       if (e.goal == "bed") {
///         Scene bed = cat.load_model(e);  // e.width x e.height x e.depth, base at y = 0
///       }
///   }
#include <beyond/core/io.hpp>
#include <beyond/scene/name_patterns.hpp>
#include <beyond/scene/scene.hpp>

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace beyond {

/// One model of a catalogue (the `key#N` lines of one N).
struct FurnitureEntry {
  int index = 0;                  ///< N
  std::string id;                 ///< `id#N`, e.g. "Blend Swap CC-0#bed1"
  std::string name;               ///< `name#N`, e.g. "Bed" (UTF-8)
  std::string catalog_category;   ///< `category#N`, Sweet Home 3D's own ("Bedroom", "Kitchen")
  std::vector<std::string> tags;  ///< `tags#N`, split at commas
  std::string creator;            ///< `creator#N` (may be empty)
  std::string model;              ///< `model#N`: the model's path inside the archive, no leading /
  bool multi_part = false;  ///< `multiPartModel#N`: the model's folder holds its MTL, textures
  double width = 0.0;       ///< x extent (m; the catalogue gives cm)
  double depth = 0.0;       ///< z extent (m)
  double height = 0.0;      ///< y extent (m)
  double elevation = 0.0;   ///< height of its base above the floor (m)
  /// `modelRotation#N` (row-major 3 x 3, applied to the model before scaling); identity when none.
  std::array<double, 9> model_rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  bool door_or_window = false;  ///< `doorOrWindow#N`
  bool staircase = false;       ///< has a `staircaseCutOutShape#N`
  /// What the name-pattern table makes of its name: an object of `category` (a goal class or a
  /// distractor), structure, a door, ignored or unmatched; `rule` is the rule that decided.
  NameKind kind = NameKind::Unmatched;
  std::string category;
  std::string rule;
  /// The goal class (of CategoryTable::thesis_default()) the category counts as: "couch" for a
  /// sofa, "dining table" for a table, "potted plant" for a plant; "" for none.
  std::string goal;
};

/// A catalogue and its entries, in file order of N.
struct FurnitureCatalog {
  std::string path;                                  ///< the archive as given
  std::string id, name, version, license, provider;  ///< the catalogue's own keys
  std::string content_hash;  ///< FNV-1a 64 of the archive's bytes (16 hex digits): for manifests
  std::vector<FurnitureEntry> entries;

  /// Reads a catalogue, classifying each entry's name with `names`.
  /// @throws InputError naming the file: not found, not a zip archive, no
  ///         PluginFurnitureCatalog.properties in it, a bad \u escape, an entry without a model
  ///         or with a size that is not a positive number (field `width#N` ...), a modelRotation
  ///         that is not 9 numbers, or a model path not in the archive.
  static FurnitureCatalog read(const fs::path& sh3f,
                               const NamePatternTable& names = NamePatternTable::builtin());

  /// The model of `entry` as a Scene (id = the entry's id; every triangle structure, object id 0):
  /// its meshes read from the archive, rotated by model_rotation, scaled per axis to width x
  /// height x depth, centred on x and z, its base at y = 0 (placement adds elevation). Every
  /// vertex has a colour from its material: the diffuse texture at the vertex's uv (nearest
  /// texel) where the texture reads, else the material's diffuse colour.
  /// @throws InputError (file = "<archive>:<model>") when assimp cannot read it or it has no
  ///         triangles.
  Scene load_model(const FurnitureEntry& entry) const;
};

/// The models of some catalogues, by goal class and by category, for the generated houses
/// (generate_house): each
/// model read from its archive once, when first asked for, and kept. Models with more triangles
/// than `max_triangles`, and models assimp cannot read, are left out (skipped() says which and
/// why), so a house's geometry stays light enough to render and build a navmesh from quickly.
/// Thread-safe: model() reads a model under a lock, so first loads from several threads run one
/// at a time.
class FurnitureLibrary {
 public:
  struct Options {
    size_t max_triangles = 25000;  ///< models above this are not used
    /// An object keeps its boxes when even its class's best-fitting model would be stretched
    /// more than this: the largest |ln(object size / model size)| over the three axes.
    double max_stretch = 0.85;
  };
  /// A model: catalogue index and entry index in it.
  struct Ref {
    int catalogue = 0;
    int entry = 0;
  };

  FurnitureLibrary(std::vector<FurnitureCatalog> catalogues, Options options);
  FurnitureLibrary(FurnitureLibrary&&) noexcept;
  FurnitureLibrary& operator=(FurnitureLibrary&&) noexcept;
  ~FurnitureLibrary();

  /// Reads the catalogues of each folder or file (list_furniture_catalogues), in that order.
  /// @throws InputError as FurnitureCatalog::read and list_furniture_catalogues do.
  static FurnitureLibrary open(const std::vector<fs::path>& dirs_or_files, Options options);

  const std::vector<FurnitureCatalog>& catalogues() const;
  const Options& options() const;
  /// The models whose entry's goal is `goal_class`, in catalogue then entry order (empty for a
  /// class no catalogue has).
  const std::vector<Ref>& models_of(const std::string& goal_class) const;
  /// The models whose entry is an object of `category` (the name-pattern table's category, e.g.
  /// "lamp", "sink", "shelving"), in catalogue then entry order.
  const std::vector<Ref>& models_in_category(const std::string& category) const;
  const FurnitureEntry& entry(Ref r) const;
  const FurnitureCatalog& catalogue(Ref r) const;
  /// The model (FurnitureCatalog::load_model), read on first use; nullptr for one left out.
  const Scene* model(Ref r) const;
  /// The models left out so far: (entry id, reason), in the order they were met.
  std::vector<std::pair<std::string, std::string>> skipped() const;
  /// FNV-1a 64 (16 hex digits) of the catalogues' content hashes, in order, and the options:
  /// what a house built from this library depends on beyond its seed (and the build: the
  /// name-pattern table, assimp's and OpenCV's readers).
  std::string hash() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// The catalogues of a folder (`*.sh3f`, sorted by name), or the file itself when given one.
/// @throws InputError for a path that does not exist or a folder with no catalogue.
std::vector<fs::path> list_furniture_catalogues(const fs::path& dir_or_file);

/// Debian's furniture folder (/usr/share/sweethome3d/furniture) when it holds a catalogue, else
/// an empty path.
fs::path default_furniture_dir();

/// Java properties text (ISO-8859-1: each byte one code point; \uXXXX escapes, surrogate pairs
/// joined) to (key, value) pairs in file order, as UTF-8. Comments (# and !), blank lines, line
/// continuations (an odd number of trailing backslashes), the separators `=`, `:` or blanks, and
/// the escapes \t \n \r \f \\ follow java.util.Properties.load.
/// @throws InputError (file = `name_for_errors`, field = the line number) for a malformed \u.
std::vector<std::pair<std::string, std::string>> parse_properties(
    const std::string& text, const std::string& name_for_errors);

}  // namespace beyond
