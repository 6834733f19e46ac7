#pragma once
// Strict YAML loading and saving of parameter structs (see params.h).

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "core/common/params.h"

namespace parallax {

/// A parsed YAML document plus command-line overrides. Copies share the parsed tree.
class ParamDocument {
 public:
  /// Throws FileError naming the file if it is missing or not valid YAML.
  static ParamDocument fromFile(const std::filesystem::path& path);
  /// `source` names the text in error messages (e.g. "--config" or a file name).
  static ParamDocument fromString(std::string_view yaml, std::string source = "<string>");
  ParamDocument();

  /// Applies an override "a.b.c=value"; the value is parsed as a YAML scalar or flow
  /// sequence. Throws ConfigError when the assignment is malformed.
  void set(std::string_view assignment);

  /// Reads every field of the visited struct. Unknown keys, wrong types and values outside
  /// the accepted range throw ConfigError naming the source and the full key path.
  void read(const std::function<void(ParamVisitor&)>& visit) const;

  /// The sub-document under `key` (empty when absent), for splitting one file into parts.
  ParamDocument child(std::string_view key) const;
  bool has(std::string_view key) const;
  const std::string& source() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

/// Loads a parameter struct from a document and validates it.
template <ParamStruct T>
T readParams(const ParamDocument& doc) {
  T params;
  doc.read([&params](ParamVisitor& v) { params.visit(v); });
  try {
    validateParams(params);
  } catch (const ConfigError& e) {
    throw ConfigError(doc.source() + ": " + e.what());
  }
  return params;
}

/// Serialises the visited struct as YAML (every field, defaults included).
std::string writeParams(const std::function<void(ParamVisitor&)>& visit);

template <ParamStruct T>
std::string writeParams(const T& params) {
  T copy = params;
  return writeParams([&copy](ParamVisitor& v) { copy.visit(v); });
}

}  // namespace parallax
