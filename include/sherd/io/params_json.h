// SegmentParams as JSON: the "parameters" object of the report, and the
// file `sherd segment --params` reads (the same keys, any subset).
#pragma once

#include "sherd/pipeline.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace sherd {

/// Every parameter under its flag name (omega, beta, gamma, ...).
[[nodiscard]] nlohmann::json params_to_json(const SegmentParams& params);

/// Overrides the fields of `params` present in `json`.
/// \throw InvalidParams on an unknown key or a value of the wrong type.
void params_from_json(const nlohmann::json& json, SegmentParams& params);

/// Reads a params file written by params_to_json or by `sherd calibrate`.
/// \throw IoError, InvalidInput naming the file.
[[nodiscard]] SegmentParams read_params_file(const std::filesystem::path& path, SegmentParams defaults = {});

}  // namespace sherd
