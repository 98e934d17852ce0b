#pragma once
/// @file Reading and writing Habitat episode datasets (json.gz), ObjectNav and PointNav.
///
/// Layouts (Habitat's own):
///  - Split:   `{dir}/{split}.json.gz` holds every episode (and, for ObjectNav, goals_by_category
///             and the category maps).
///  - Content: `{dir}/{split}.json.gz` holds `"episodes": []` (plus the category maps), and
///             `{dir}/content/{scene}.json.gz` holds each scene's episodes and goals.
///
/// Reading is strict: a corrupt or truncated file, a missing required key, a wrong type, a
/// non-finite coordinate (nlohmann writes NaN/inf as null) or an ObjectNav episode whose category
/// has no goals for its scene throws InputError(file, field path, message), e.g.
/// ("val/content/x.json.gz", "episodes[3].start_position", "coordinate 1 is not a finite number").
/// Unknown keys at every level are kept and written back in their original order.
#include <beyond/task/episode.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace beyond {

/// The task's stable name, as result lines and options write it: "objectnav" / "pointnav"
/// (task_name() gives the display form "ObjectNav" / "PointNav").
const char* to_string(EpisodeDataset::Task task);
/// Inverse of to_string(EpisodeDataset::Task); nullopt for any other text.
std::optional<EpisodeDataset::Task> parse_task(std::string_view text);

enum class DatasetLayout { Split, Content };

/// Reads a dataset from
///  - a split file `{split}.json.gz`: when it has no episodes and a `content/` folder lies beside
///    it, every `content/*.json.gz` is read too (in file name order) and merged in;
///  - a split folder: its `{folder name}.json.gz` (or its only `*.json.gz`), and/or its `content/`;
///  - a `content` folder (one without a content/ of its own): every `*.json.gz` in it.
/// The task is ObjectNav when any file has goals_by_category or category_to_task_category_id, or
/// any episode has object_category; PointNav otherwise.
/// @throws InputError on any bad input (see the file comment).
EpisodeDataset read_dataset(const fs::path& path);

/// Parses one already-loaded dataset document (a split or a content file) on its own; errors name
/// `file`. Goals are checked against this document only.
EpisodeDataset parse_dataset(const ordered_json& doc, const std::string& file);

/// The JSON document of a whole dataset in the Split layout (what write_dataset writes).
ordered_json dataset_to_json(const EpisodeDataset& dataset);

/// Writes `dataset` under `out_dir` as `{split_name}.json.gz` (and `content/{scene}.json.gz` for
/// the Content layout). Output is byte-deterministic: fixed key order (Habitat's known keys first,
/// then unknown ones in their original order), compact JSON, gzip with mtime 0. Each file is
/// written atomically. In the Content layout, goals whose key matches no episode's scene stay in
/// the split file; episodes come back from read_dataset grouped by scene, scenes in name order.
/// @throws UsageError when out_dir/content already holds json.gz files this write would not
///         replace (they would be merged into the dataset on the next read); nothing is written.
void write_dataset(const EpisodeDataset& dataset, const fs::path& out_dir,
                   const std::string& split_name, DatasetLayout layout);

}  // namespace beyond
