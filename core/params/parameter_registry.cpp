// SPDX-License-Identifier: MIT
#include "core/params/parameter_registry.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "core/common/errors.h"
#include "core/common/json_limits.h"
#include "core/common/json_locator.h"

namespace cmg::core {
namespace {

std::string formatNumber(double v) {
  // The shortest text that reads back as the same double, in plain notation where that is
  // natural (40, not 4e+01; 0.027, not 2.7e-02); exponents only for very large or small values.
  const double mag = std::fabs(v);
  const bool plain = v == 0.0 || (mag >= 1e-4 && mag < 1e15);
  char buf[64];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) != v) continue;
    if (plain && std::strchr(buf, 'e')) continue;
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Edit distance for "did you mean" hints on unknown names.
std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

const char* toString(ParamType type) {
  switch (type) {
    case ParamType::Number:
      return "number";
    case ParamType::Integer:
      return "integer";
    case ParamType::Bool:
      return "bool";
    case ParamType::Enum:
      return "enum";
  }
  return "?";
}

std::size_t ParameterRegistry::add(ParamSpec spec) {
  if (spec.name.empty()) throw InputError("parameter with an empty name");
  if (find(spec.name)) throw InputError("duplicate parameter '" + spec.name + "'");
  if (spec.type == ParamType::Bool) {
    spec.min = 0;
    spec.max = 1;
  }
  if (spec.type == ParamType::Enum) {
    if (spec.choices.empty()) throw InputError("parameter " + spec.name + ": enum without choices");
    spec.min = 0;
    spec.max = static_cast<double>(spec.choices.size() - 1);
  }
  if (!(spec.min <= spec.max)) {
    throw InputError("parameter " + spec.name + ": min " + formatNumber(spec.min) +
                     " is above max " + formatNumber(spec.max));
  }
  specs_.push_back(spec);
  values_.push_back(spec.defaultValue);
  const std::string reason = validate(specs_.size() - 1, spec.defaultValue);
  if (!reason.empty()) {
    specs_.pop_back();
    values_.pop_back();
    throw InputError("parameter " + spec.name + ": default " + reason);
  }
  return specs_.size() - 1;
}

std::optional<std::size_t> ParameterRegistry::find(std::string_view name) const {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].name == name) return i;
  }
  return std::nullopt;
}

std::size_t ParameterRegistry::indexOf(std::string_view name) const {
  if (auto i = find(name)) return *i;
  std::string hint;
  std::size_t best = 4;
  for (const auto& s : specs_) {
    const std::size_t d = editDistance(name, s.name);
    if (d < best) {
      best = d;
      hint = s.name;
    }
  }
  std::string msg = "unknown parameter '" + std::string(name) + "'";
  if (!rigName_.empty()) msg += " for rig " + rigName_;
  if (!hint.empty()) msg += " (did you mean '" + hint + "'?)";
  throw InputError(msg);
}

std::string ParameterRegistry::validate(std::size_t index, double v) const {
  const ParamSpec& s = specs_.at(index);
  if (!std::isfinite(v)) return "value " + formatNumber(v) + " is not a finite number";
  if (s.type != ParamType::Number && v != std::floor(v)) {
    return "value " + formatNumber(v) + " is not a whole number (" + toString(s.type) + ")";
  }
  if (v < s.min || v > s.max) {
    return "value " + format(index, v) + " is outside [" + formatNumber(s.min) + ", " +
           formatNumber(s.max) + "]" + (s.unit.empty() ? "" : " " + s.unit);
  }
  return {};
}

double ParameterRegistry::parse(std::size_t index, std::string_view text) const {
  const ParamSpec& s = specs_.at(index);
  const std::string t(text);
  switch (s.type) {
    case ParamType::Bool:
      if (t == "true" || t == "1" || t == "on" || t == "yes") return 1.0;
      if (t == "false" || t == "0" || t == "off" || t == "no") return 0.0;
      throw InputError("parameter " + s.name + ": '" + t + "' is not a bool (true or false)");
    case ParamType::Enum: {
      for (std::size_t c = 0; c < s.choices.size(); ++c) {
        if (s.choices[c] == t) return static_cast<double>(c);
      }
      std::string list;
      for (const auto& c : s.choices) list += (list.empty() ? "" : " | ") + c;
      throw InputError("parameter " + s.name + ": '" + t + "' is not one of " + list);
    }
    case ParamType::Number:
    case ParamType::Integer: {
      char* end = nullptr;
      const double v = std::strtod(t.c_str(), &end);
      if (t.empty() || end == t.c_str() || *end != '\0') {
        throw InputError("parameter " + s.name + ": '" + t + "' is not a number");
      }
      return v;
    }
  }
  throw InputError("parameter " + s.name + ": unknown type");
}

void ParameterRegistry::set(std::size_t index, double v) {
  const std::string reason = validate(index, v);
  if (!reason.empty()) throw InputError("parameter " + specs_.at(index).name + ": " + reason);
  values_[index] = v;
}

void ParameterRegistry::setFromText(std::string_view name, std::string_view text) {
  const std::size_t i = indexOf(name);
  set(i, parse(i, text));
}

void ParameterRegistry::applyAssignment(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw InputError("--set '" + std::string(assignment) + "': expected NAME=VALUE");
  }
  setFromText(assignment.substr(0, eq), assignment.substr(eq + 1));
}

std::string ParameterRegistry::format(std::size_t index, double v) const {
  const ParamSpec& s = specs_.at(index);
  switch (s.type) {
    case ParamType::Bool:
      return v != 0.0 ? "true" : "false";
    case ParamType::Enum: {
      const auto c = static_cast<std::size_t>(v);
      return (v >= 0 && c < s.choices.size()) ? s.choices[c] : formatNumber(v);
    }
    default:
      return formatNumber(v);
  }
}

nlohmann::json ParameterRegistry::toJsonValue(std::size_t index, double v) const {
  const ParamSpec& s = specs_.at(index);
  switch (s.type) {
    case ParamType::Bool:
      return v != 0.0;
    case ParamType::Enum:
      return format(index, v);
    case ParamType::Integer:
      return static_cast<long long>(v);
    default:
      return v;
  }
}

double ParameterRegistry::fromJsonValue(std::size_t index, const nlohmann::json& j) const {
  const ParamSpec& s = specs_.at(index);
  if (j.is_string()) return parse(index, j.get<std::string>());
  if (j.is_boolean()) {
    if (s.type != ParamType::Bool) {
      throw InputError("parameter " + s.name + ": a bool is not a " + toString(s.type));
    }
    return j.get<bool>() ? 1.0 : 0.0;
  }
  if (j.is_number()) {
    if (s.type == ParamType::Enum) {
      throw InputError("parameter " + s.name + ": " + j.dump() + " is not one of its choices");
    }
    return j.get<double>();
  }
  throw InputError("parameter " + s.name + ": " + j.dump() + " is not a " + toString(s.type));
}

nlohmann::json ParameterRegistry::valuesJson() const {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < specs_.size(); ++i) out[specs_[i].name] = toJsonValue(i, values_[i]);
  return out;
}

nlohmann::json ParameterRegistry::describeJson() const {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const ParamSpec& s = specs_[i];
    nlohmann::json e = {{"name", s.name},
                        {"type", toString(s.type)},
                        {"unit", s.unit},
                        {"default", toJsonValue(i, s.defaultValue)},
                        {"value", toJsonValue(i, values_[i])},
                        {"description", s.description},
                        {"assumed", s.assumed},
                        {"live", s.live}};
    if (s.type == ParamType::Enum) {
      e["choices"] = s.choices;
    } else if (s.type != ParamType::Bool) {
      e["min"] = std::isfinite(s.min) ? nlohmann::json(s.min) : nlohmann::json(nullptr);
      e["max"] = std::isfinite(s.max) ? nlohmann::json(s.max) : nlohmann::json(nullptr);
    }
    out.push_back(e);
  }
  return out;
}

void ParameterRegistry::applyValuesJson(const nlohmann::json& values,
                                        const std::string& sourceName) {
  if (!values.is_object()) throw InputError(sourceName + ": expected an object of name: value");
  std::vector<std::pair<std::size_t, double>> staged;
  for (auto it = values.begin(); it != values.end(); ++it) {
    std::size_t index = 0;
    double v = 0;
    try {
      index = indexOf(it.key());
      v = fromJsonValue(index, it.value());
      const std::string reason = validate(index, v);
      if (!reason.empty()) throw InputError("parameter " + it.key() + ": " + reason);
    } catch (const InputError& e) {
      throw InputError(sourceName + ": " + e.what());
    }
    staged.emplace_back(index, v);
  }
  for (const auto& [index, v] : staged) values_[index] = v;
}

void ParameterRegistry::resetToDefaults() {
  for (std::size_t i = 0; i < specs_.size(); ++i) values_[i] = specs_[i].defaultValue;
}

ParameterRegistry ParameterRegistry::fromRigFile(const std::string& path) {
  std::string text;
  const nlohmann::json root = readJsonFile(path, &text);
  return fromRigJson(root, text, path);
}

ParameterRegistry ParameterRegistry::fromRigText(const std::string& text, const std::string& path) {
  return fromRigJson(parseJsonText(text, path), text, path);
}

ParameterRegistry ParameterRegistry::fromRigJson(const nlohmann::json& root,
                                                 const std::string& text, const std::string& path) {
  // The positions of the values are only needed for an error message: scanned then, not for
  // every rig file read (the scan and its map were a quarter of a gyrobike run's set-up).
  auto fail = [&](const std::string& pointer, const std::string& msg) -> InputError {
    return InputError(JsonLocator(text).where(path, pointer) + ": " + msg);
  };
  if (!root.is_object()) throw fail("", "a rig file must be a JSON object");
  ParameterRegistry reg;
  reg.sourceFile_ = path;
  if (!root.contains("rig") || !root["rig"].is_string())
    throw fail("", "missing string field 'rig'");
  reg.rigName_ = root["rig"].get<std::string>();
  reg.title_ = reg.rigName_;
  if (root.contains("title")) {
    if (!root["title"].is_string()) throw fail("/title", "field 'title' must be a string");
    reg.title_ = root["title"].get<std::string>();
  }
  if (!root.contains("parameters") || !root["parameters"].is_array()) {
    throw fail("", "missing array field 'parameters'");
  }
  const auto& params = root["parameters"];
  for (std::size_t k = 0; k < params.size(); ++k) {
    const std::string ptr = "/parameters/" + std::to_string(k);
    const auto& p = params[k];
    if (!p.is_object()) throw fail(ptr, "a parameter must be an object");
    ParamSpec s;
    if (!p.contains("name") || !p["name"].is_string())
      throw fail(ptr, "missing string field 'name'");
    s.name = p["name"].get<std::string>();
    // Optional fields of the wrong JSON type are refused by name (nlohmann's value() would
    // throw its own type_error, which names neither the file nor the field).
    auto stringField = [&](const char* field, const std::string& fallback) {
      if (!p.contains(field)) return fallback;
      if (!p[field].is_string()) {
        throw fail(ptr + "/" + field, "parameter " + s.name + ": field '" + field + "' value " +
                                          p[field].dump() + " is not a string");
      }
      return p[field].get<std::string>();
    };
    auto boolField = [&](const char* field, bool fallback) {
      if (!p.contains(field)) return fallback;
      if (!p[field].is_boolean()) {
        throw fail(ptr + "/" + field, "parameter " + s.name + ": field '" + field + "' value " +
                                          p[field].dump() + " is not true or false");
      }
      return p[field].get<bool>();
    };
    const std::string type = stringField("type", "number");
    if (type == "number") {
      s.type = ParamType::Number;
    } else if (type == "integer") {
      s.type = ParamType::Integer;
    } else if (type == "bool") {
      s.type = ParamType::Bool;
    } else if (type == "enum") {
      s.type = ParamType::Enum;
    } else {
      throw fail(ptr + "/type", "parameter " + s.name + ": field 'type' has unknown value '" +
                                    type + "' (number | integer | bool | enum)");
    }
    auto numberField = [&](const char* field, double fallback) {
      if (!p.contains(field)) return fallback;
      if (!p[field].is_number()) {
        throw fail(ptr + "/" + field, "parameter " + s.name + ": field '" + field + "' value " +
                                          p[field].dump() + " is not a number");
      }
      return p[field].get<double>();
    };
    s.min = numberField("min", s.min);
    s.max = numberField("max", s.max);
    s.unit = stringField("unit", "");
    s.description = stringField("description", "");
    s.assumed = boolField("assumed", false);
    s.live = boolField("live", true);
    if (s.type == ParamType::Enum) {
      if (!p.contains("choices") || !p["choices"].is_array() || p["choices"].empty()) {
        throw fail(ptr, "parameter " + s.name + ": an enum needs a non-empty 'choices' array");
      }
      for (const auto& c : p["choices"]) {
        if (!c.is_string()) {
          throw fail(ptr + "/choices",
                     "parameter " + s.name + ": choice " + c.dump() + " is not a string");
        }
        s.choices.push_back(c.get<std::string>());
      }
    }
    if (!p.contains("default"))
      throw fail(ptr, "parameter " + s.name + ": missing field 'default'");
    // Parse the default through the same path as any other value, with a temporary spec.
    ParameterRegistry scratch;
    ParamSpec probe = s;
    probe.defaultValue =
        probe.type == ParamType::Enum ? 0 : (std::isfinite(probe.min) ? probe.min : 0);
    try {
      scratch.add(probe);
      s.defaultValue = scratch.fromJsonValue(0, p["default"]);
      reg.add(s);
    } catch (const InputError& e) {
      throw fail(ptr + "/default", e.what());
    }
  }
  return reg;
}

}  // namespace cmg::core
