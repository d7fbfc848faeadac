// Small JSON helpers every report uses.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>

namespace granpack::io {

// JSON has no NaN or infinity: the number, or null where it is not finite.
nlohmann::json finite_or_null(double v);

// The parsed file, or null where it is absent or not JSON.
nlohmann::json read_json_or_null(const std::filesystem::path& file);

}  // namespace granpack::io
