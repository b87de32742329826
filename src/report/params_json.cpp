#include "sherd/report/params_json.h"

#include "sherd/errors.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <system_error>
#include <utility>

namespace sherd {


nlohmann::json params_to_json(const SegmentParams& params) {
  nlohmann::json json = nlohmann::json::object();
  for_each_param(params, [&](const char* name, const auto& value, const char*) { json[name] = value; });
  for_each_threshold(params, [&](const char* name, const RoughThresholdParams& t, const char*) {
    json[name] = t.fixed ? nlohmann::json(*t.fixed) : nlohmann::json("auto");
  });
  return json;
}

void params_from_json(const nlohmann::json& json, SegmentParams& params) {
  if (!json.is_object()) throw InvalidParams("parameters must be a JSON object");
  for (const auto& [key, value] : json.items()) {
    bool known = false;
    for_each_threshold(params, [&](const char* name, RoughThresholdParams& t, const char*) {
      if (key != name) return;
      known = true;
      if (value.is_string() && value.get<std::string>() == "auto") t.fixed.reset();
      else if (value.is_number()) t.fixed = value.get<double>();
      else throw InvalidParams(fmt::format("{} must be a number or \"auto\"", name));
    });
    for_each_param(params, [&](const char* name, auto& field, const char*) {
      if (key != name) return;
      known = true;
      using T = std::decay_t<decltype(field)>;
      const bool ok = std::is_same_v<T, bool> ? value.is_boolean()
                      : std::is_integral_v<T> ? value.is_number_integer()
                                              : value.is_number();
      if (!ok) throw InvalidParams(fmt::format("parameter {} has the wrong type ({})", key, value.type_name()));
      if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
        // get<T> would wrap a value T cannot hold (-1 into a count) without a word.
        const bool fits = value.is_number_unsigned()
                              ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max())
                              : std::in_range<T>(value.get<std::int64_t>());
        if (!fits) throw InvalidParams(fmt::format("parameter {} = {} is out of range", key, value.dump()));
      }
      field = value.get<T>();
    });
    // Keys a report carries beside the parameters are ignored, not errors.
    if (!known && key != "roughness_threshold_used" && key != "fit_threshold_used")
      throw InvalidParams(fmt::format("unknown parameter {}", key));
  }
}

SegmentParams read_params_file(const std::filesystem::path& path, SegmentParams defaults) {
  std::error_code ec;
  // A folder opens as a file, and then reads as nothing.
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, "is a folder, not a parameters file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open parameters file: " + std::string(std::strerror(errno)));
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    // "[json.exception.parse_error.101] parse error at line 2, ...": the words after the tag.
    const std::string what = e.what();
    const std::size_t tag = what.find("] ");
    throw InvalidInput(path, "not valid JSON: " + (tag == std::string::npos ? what : what.substr(tag + 2)));
  }
  // A full report (sherd segment's NAME.json) holds them under "parameters".
  if (json.is_object() && json.contains("parameters")) json = json["parameters"];
  try {
    params_from_json(json, defaults);
    validate(defaults);
  } catch (const InvalidParams& e) {
    throw InvalidInput(path, e.what());
  }
  return defaults;
}

}  // namespace sherd
