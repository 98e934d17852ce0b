#pragma once
/// @file A model directory's card (MODEL_DIR/card.json, "beyond-model/1"), as every learned
/// module checks it before loading weights. Torch-free.
#include <beyond/core/io.hpp>

#include <string>

namespace beyond {

/// MODEL_DIR/card.json, checked: present, of `kind` ("goal-net", "potential-net"), with a
/// config, and model.pt present with the card's sha256 (InputError naming the file otherwise).
json read_model_card(const fs::path& model_dir, const std::string& kind);

}  // namespace beyond
