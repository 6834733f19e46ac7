#include "core/common/yaml_params.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace parallax {
namespace {

std::string joinPath(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

// Reads a struct from a YAML map. Records which keys were visited so that anything else in
// the map is reported as unknown after the visit.
class ReadVisitor final : public ParamVisitor {
 public:
  ReadVisitor(YAML::Node node, std::string prefix, std::string source)
      : node_(std::move(node)), prefix_(std::move(prefix)), source_(std::move(source)) {
    if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
      fail(prefix_.empty() ? "<root>" : prefix_, "expected a map of keys");
    }
  }

  using ParamVisitor::value;
  void value(std::string_view key, double& v) override { scalar(key, v, "a number"); }
  void value(std::string_view key, int& v) override { scalar(key, v, "an integer"); }
  void value(std::string_view key, std::uint64_t& v) override {
    scalar(key, v, "a non-negative integer");
  }
  void value(std::string_view key, bool& v) override { scalar(key, v, "true or false"); }
  void value(std::string_view key, std::string& v) override { scalar(key, v, "a string"); }

  void value(std::string_view key, std::vector<double>& v) override {
    const auto n = take(key);
    if (!n) return;
    v = numberList(*n, path(key));
  }

  void value(std::string_view key, std::vector<std::vector<double>>& v) override {
    const auto n = take(key);
    if (!n) return;
    if (!n->IsSequence()) fail(path(key), "expected a list of number lists");
    v.clear();
    for (std::size_t i = 0; i < n->size(); ++i) {
      v.push_back(numberList((*n)[i], path(key) + "[" + std::to_string(i) + "]"));
    }
  }

  void group(std::string_view key, const std::function<void(ParamVisitor&)>& fn) override {
    const auto n = take(key);
    ReadVisitor sub(n ? *n : YAML::Node(YAML::NodeType::Map), path(key), source_);
    fn(sub);
    sub.checkAllKeysUsed();
  }

  void list(std::string_view key, std::size_t& count,
            const std::function<void(std::size_t, ParamVisitor&)>& fn) override {
    const auto n = take(key);
    if (!n) return;  // keep the defaults
    if (!n->IsSequence()) fail(path(key), "expected a list");
    count = n->size();
    for (std::size_t i = 0; i < count; ++i) {
      ReadVisitor sub((*n)[i], path(key) + "[" + std::to_string(i) + "]", source_);
      fn(i, sub);
      sub.checkAllKeysUsed();
    }
  }

  std::string path(std::string_view key) const override { return joinPath(prefix_, key); }

  void checkAllKeysUsed() const {
    if (!node_.IsDefined() || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      if (!used_.contains(key)) fail(path(key), "unknown key");
    }
  }

 private:
  [[noreturn]] void fail(const std::string& key_path, const std::string& reason) const {
    throw ConfigError(source_ + ": " + key_path + ": " + reason);
  }

  // The value under `key`, or nullopt when absent or null (the default is kept).
  std::optional<YAML::Node> take(std::string_view key) {
    used_.insert(std::string(key));
    if (!node_.IsDefined() || !node_.IsMap()) return std::nullopt;
    // Const access: yaml-cpp's non-const operator[] would insert the key.
    const YAML::Node& map = node_;
    YAML::Node n = map[std::string(key)];
    if (!n.IsDefined() || n.IsNull()) return std::nullopt;
    return n;
  }

  template <class T>
  void scalar(std::string_view key, T& v, const char* expected) {
    const auto n = take(key);
    if (!n) return;
    if (!n->IsScalar()) fail(path(key), std::string("expected ") + expected);
    try {
      v = n->as<T>();
    } catch (const YAML::Exception&) {
      fail(path(key), "'" + n->Scalar() + "' is not " + expected);
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) fail(path(key), "must be finite");
    }
  }

  std::vector<double> numberList(const YAML::Node& n, const std::string& where) const {
    if (!n.IsSequence()) fail(where, "expected a list of numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      try {
        out.push_back(n[i].as<double>());
      } catch (const YAML::Exception&) {
        fail(where + "[" + std::to_string(i) + "]", "not a number");
      }
      if (!std::isfinite(out.back())) fail(where, "must be finite");
    }
    return out;
  }

  YAML::Node node_;
  std::string prefix_;
  std::string source_;
  std::set<std::string> used_;
};

class WriteVisitor final : public ParamVisitor {
 public:
  explicit WriteVisitor(YAML::Emitter& out) : out_(out) {}
  using ParamVisitor::value;
  void value(std::string_view key, double& v) override { emit(key, v); }
  void value(std::string_view key, int& v) override { emit(key, v); }
  void value(std::string_view key, std::uint64_t& v) override { emit(key, v); }
  void value(std::string_view key, bool& v) override { emit(key, v); }
  void value(std::string_view key, std::string& v) override { emit(key, v); }
  void value(std::string_view key, std::vector<double>& v) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::Flow << v;
  }
  void value(std::string_view key, std::vector<std::vector<double>>& v) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::BeginSeq;
    for (const auto& row : v) out_ << YAML::Flow << row;
    out_ << YAML::EndSeq;
  }
  void group(std::string_view key, const std::function<void(ParamVisitor&)>& fn) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::BeginMap;
    fn(*this);
    out_ << YAML::EndMap;
  }
  void list(std::string_view key, std::size_t& count,
            const std::function<void(std::size_t, ParamVisitor&)>& fn) override {
    out_ << YAML::Key << std::string(key) << YAML::Value << YAML::BeginSeq;
    for (std::size_t i = 0; i < count; ++i) {
      out_ << YAML::BeginMap;
      fn(i, *this);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }
  std::string path(std::string_view key) const override { return std::string(key); }

 private:
  template <class T>
  void emit(std::string_view key, const T& v) {
    out_ << YAML::Key << std::string(key) << YAML::Value << v;
  }
  YAML::Emitter& out_;
};

}  // namespace

struct ParamDocument::Impl {
  YAML::Node root{YAML::NodeType::Map};
  std::string source = "<defaults>";
};

ParamDocument::ParamDocument() : impl_(std::make_shared<Impl>()) {}

ParamDocument ParamDocument::fromFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path.string() + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return fromString(text.str(), path.string());
  } catch (const ConfigError& e) {
    throw FileError(e.what());
  }
}

ParamDocument ParamDocument::fromString(std::string_view yaml, std::string source) {
  ParamDocument doc;
  doc.impl_->source = std::move(source);
  try {
    YAML::Node root = YAML::Load(std::string(yaml));
    if (root && !root.IsNull()) {
      if (!root.IsMap()) throw ConfigError(doc.impl_->source + ": expected a map at the top");
      doc.impl_->root = root;
    }
  } catch (const YAML::ParserException& e) {
    throw ConfigError(doc.impl_->source + ": invalid YAML at line " +
                      std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return doc;
}

void ParamDocument::set(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw ConfigError("--set '" + std::string(assignment) + "': expected key=value");
  }
  const std::string key(assignment.substr(0, eq));
  const std::string text(assignment.substr(eq + 1));
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError("--set " + key + ": cannot parse '" + text + "'");
  }
  // Copy on write: other documents sharing the tree keep theirs.
  auto impl = std::make_shared<Impl>(*impl_);
  impl->root = YAML::Clone(impl_->root);
  YAML::Node node = impl->root;
  std::stringstream parts(key);
  std::string part;
  std::vector<std::string> path;
  while (std::getline(parts, part, '.')) {
    if (part.empty()) throw ConfigError("--set " + key + ": empty key component");
    path.push_back(part);
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    // yaml-cpp Node assignment copies values into the referenced node; reset() rebinds.
    const YAML::Node& current = node;
    if (!current[path[i]].IsDefined() || current[path[i]].IsNull()) {
      node[path[i]] = YAML::Node(YAML::NodeType::Map);
    }
    YAML::Node next;
    next.reset(node[path[i]]);
    if (!next.IsMap()) throw ConfigError("--set " + key + ": " + path[i] + " is not a map");
    node.reset(next);
  }
  node[path.back()] = value;
  impl->source = impl_->source + " (with --set)";
  impl_ = std::move(impl);
}

void ParamDocument::read(const std::function<void(ParamVisitor&)>& visit) const {
  ReadVisitor reader(impl_->root, "", impl_->source);
  visit(reader);
  reader.checkAllKeysUsed();
}

ParamDocument ParamDocument::child(std::string_view key) const {
  ParamDocument doc;
  doc.impl_->source = impl_->source + ":" + std::string(key);
  const YAML::Node& root = impl_->root;
  YAML::Node n = root[std::string(key)];
  if (n.IsDefined() && n.IsMap()) doc.impl_->root = n;
  else if (n.IsDefined() && !n.IsNull()) throw ConfigError(impl_->source + ": " + std::string(key) + ": expected a map");
  return doc;
}

bool ParamDocument::has(std::string_view key) const {
  const YAML::Node& root = impl_->root;
  return root[std::string(key)].IsDefined();
}

const std::string& ParamDocument::source() const { return impl_->source; }

std::string writeParams(const std::function<void(ParamVisitor&)>& visit) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  WriteVisitor writer(out);
  visit(writer);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

// ---- validation helpers ------------------------------------------------------------------

namespace {
std::string describe(std::string_view key, double value) {
  std::ostringstream s;
  s << key << " = " << value;
  return s.str();
}
}  // namespace

void checkPositive(std::string_view key, double value) {
  if (!(value > 0.0)) throw ConfigError(describe(key, value) + ": must be positive");
}

void checkNonNegative(std::string_view key, double value) {
  if (!(value >= 0.0)) throw ConfigError(describe(key, value) + ": must not be negative");
}

void checkRange(std::string_view key, double value, double min, double max) {
  if (!(value >= min && value <= max)) {
    std::ostringstream s;
    s << describe(key, value) << ": must be within [" << min << ", " << max << "]";
    throw ConfigError(s.str());
  }
}

void checkSize(std::string_view key, std::size_t size, std::size_t expected) {
  if (size != expected) {
    throw ConfigError(std::string(key) + ": expected " + std::to_string(expected) +
                      " values, got " + std::to_string(size));
  }
}

void checkThat(bool condition, std::string_view key, std::string_view reason) {
  if (!condition) throw ConfigError(std::string(key) + ": " + std::string(reason));
}

void ParamRange::check(std::string_view key, double value) const {
  switch (kind) {
    case Kind::kAny:
      return;
    case Kind::kPositive:
      checkPositive(key, value);
      return;
    case Kind::kNonNegative:
      checkNonNegative(key, value);
      return;
    case Kind::kBetween:
      checkRange(key, value, min, max);
      return;
  }
}

namespace {
// Walks a struct's visit() and holds each number declared with a range to it.
class RangeCheckVisitor final : public ParamVisitor {
 public:
  explicit RangeCheckVisitor(std::string prefix = {}) : prefix_(std::move(prefix)) {}
  void value(std::string_view key, double& v, const ParamRange& range) override { range.check(path(key), v); }
  void value(std::string_view key, int& v, const ParamRange& range) override { range.check(path(key), double(v)); }
  void value(std::string_view key, std::uint64_t& v, const ParamRange& range) override { range.check(path(key), double(v)); }
  void value(std::string_view, double&) override {}
  void value(std::string_view, int&) override {}
  void value(std::string_view, std::uint64_t&) override {}
  void value(std::string_view, bool&) override {}
  void value(std::string_view, std::string&) override {}
  void value(std::string_view, std::vector<double>&) override {}
  void value(std::string_view, std::vector<std::vector<double>>&) override {}
  void group(std::string_view key, const std::function<void(ParamVisitor&)>& fn) override {
    RangeCheckVisitor sub(path(key));
    fn(sub);
  }
  void list(std::string_view key, std::size_t& count, const std::function<void(std::size_t, ParamVisitor&)>& fn) override {
    for (std::size_t i = 0; i < count; ++i) {
      RangeCheckVisitor sub(path(key) + "[" + std::to_string(i) + "]");
      fn(i, sub);
    }
  }
  std::string path(std::string_view key) const override { return joinPath(prefix_, key); }

 private:
  std::string prefix_;
};
}  // namespace

void checkRanges(const std::function<void(ParamVisitor&)>& visit) {
  RangeCheckVisitor checker;
  visit(checker);
}

}  // namespace parallax
