#pragma once
/// @file A model directory's card (MODEL_DIR/model.pt.json, "beyond-model/1"), as every learned
/// module checks it before loading weights. Torch-free.
#include <beyond/core/io.hpp>

#include <string>

namespace beyond {

/// The card's file name, beside the weights it describes (MODEL_DIR/model.pt).
inline constexpr const char* kModelCardName = "model.pt.json";

/// MODEL_DIR's card, checked: present, of `kind` ("goal-net", "potential-net"), with a
/// config, and model.pt present with the card's sha256 (InputError naming the file otherwise).
json read_model_card(const fs::path& model_dir, const std::string& kind);

/// The card of a model directory: MODEL_DIR/model.pt.json, beside model.pt (or model.json, then
/// card.json, the names cards had before, when only such a one is there).
fs::path model_card_path(const fs::path& model_dir);

}  // namespace beyond
