// Small JSON helpers every report uses.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>

// std::optional as null or its value (nlohmann 3.11 has no serializer of its own).
namespace nlohmann {
template <class T>
struct adl_serializer<std::optional<T>> {
  static void to_json(json& j, const std::optional<T>& v) { j = v ? json(*v) : json(nullptr); }
  static void from_json(const json& j, std::optional<T>& v) { v = j.is_null() ? std::nullopt : std::optional<T>(j.get<T>()); }
};
}  // namespace nlohmann

namespace granpack::io {

// JSON has no NaN or infinity: the number, or null where it is not finite.
nlohmann::json finite_or_null(double v);

// The parsed file, or null where it is absent or not JSON.
nlohmann::json read_json_or_null(const std::filesystem::path& file);

}  // namespace granpack::io
