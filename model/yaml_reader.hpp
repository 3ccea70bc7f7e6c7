// Reading YAML input (arm files, their uncertainty block): a field reader that knows where it is,
// so that every message names the file, the line (1-based) and the field.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <string>

#include <Eigen/Dense>

#include "model/input_error.hpp"

namespace ejtune {

class YamlFieldReader {
 public:
  explicit YamlFieldReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                         const std::string& what) const {
    const int line = node.IsDefined() ? node.Mark().line + 1 : 0;
    throw InputError(path_, line, field, what);
  }

  void requireMap(const YAML::Node& node, const std::string& field) const {
    if (!node.IsMap()) fail(node, field, "must be a mapping of keys to values");
  }

  void rejectUnknownKeys(const YAML::Node& node, const std::string& prefix,
                         const std::set<std::string>& allowed) const {
    // yaml-cpp neither rejects a repeated key nor a non-scalar one: a repeated key would
    // silently keep the first value, a non-scalar one would throw a conversion error.
    std::set<std::string> seen;
    for (const auto& entry : node) {
      if (!entry.first.IsScalar())
        throw InputError(path_, entry.first.Mark().line + 1,
                         prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1),  // "joints"
                         "keys must be plain names, not a list or a mapping");
      const std::string key = entry.first.Scalar();
      if (!seen.insert(key).second)
        throw InputError(path_, entry.first.Mark().line + 1, prefix + key, "duplicate key");
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw InputError(path_, entry.first.Mark().line + 1, prefix + key,
                         "unknown key (allowed: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "must be a number");
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, field, "must be a number, not '" + node.Scalar() + "'");
    }
    if (!std::isfinite(value)) fail(node, field, "must be finite, not '" + node.Scalar() + "'");
    return value;
  }

  double positive(const YAML::Node& node, const std::string& field) const {
    const double value = number(node, field);
    if (value <= 0.0) fail(node, field, "must be positive, got " + node.Scalar());
    return value;
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "must be a string");
    return node.Scalar();
  }

  enum class Sign { any, nonnegative, positive };

  Eigen::VectorXd vector(const YAML::Node& node, const std::string& field, int n,
                         Sign sign) const {
    if (!node.IsSequence()) fail(node, field, "must be a list of " + std::to_string(n) + " numbers");
    if (static_cast<int>(node.size()) != n)
      fail(node, field,
           "must have " + std::to_string(n) + " entries (one per joint), has " +
               std::to_string(node.size()));
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      v[i] = number(node[i], f);
      if (sign == Sign::positive && v[i] <= 0.0)
        fail(node[i], f, "must be positive, got " + node[i].Scalar());
      if (sign == Sign::nonnegative && v[i] < 0.0)
        fail(node[i], f, "must be non-negative, got " + node[i].Scalar());
    }
    return v;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace ejtune
