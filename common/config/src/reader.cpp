#include "mmeloc/config/reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace mmeloc::config {

namespace {
std::string format_message(const std::string& file, int line, const std::string& key,
                           const std::string& problem) {
  std::string where = line > 0 ? fmt::format("{}:{}", file, line) : file;
  if (key.empty()) return fmt::format("{}: {}", where, problem);
  return fmt::format("{}: key '{}': {}", where, key, problem);
}

template <typename T>
constexpr const char* type_name() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean (true/false)";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) return "a non-negative integer";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else return "a number";
}

// Floating values in %g form (5e+12, 0.1), integers as they are.
template <typename T>
std::string number(T v) {
  if constexpr (std::is_floating_point_v<T>) return fmt::format("{:g}", v);
  else return fmt::format("{}", v);
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    default: return "an undefined value";
  }
}
}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string key_path, std::string problem)
    : std::runtime_error(format_message(file, line, key_path, problem)),
      file_(std::move(file)),
      line_(line),
      key_path_(std::move(key_path)),
      problem_(std::move(problem)) {}

namespace detail {
struct Document {
  std::string source;
  YAML::Node root;
  std::set<std::string> read_paths;  // every key path some Reader asked for
};
}  // namespace detail

Reader::Reader(std::shared_ptr<detail::Document> doc, YAML::Node node, std::string path)
    : doc_(std::move(doc)), node_(std::move(node)), path_(std::move(path)) {}

std::string Reader::child_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

int Reader::line_of(const YAML::Node& n) const {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

void Reader::fail(std::string_view key, const std::string& problem) const {
  int line = line_of(node_);
  if (!key.empty()) {
    // Point at the key's own line when it exists.
    for (const auto& kv : node_) {
      if (kv.first.Scalar() == key) {
        line = line_of(kv.first);
        break;
      }
    }
  }
  throw ConfigError(doc_->source, line, key.empty() ? path_ : child_path(key), problem);
}

bool Reader::has(std::string_view key) const {
  doc_->read_paths.insert(child_path(key));  // asking counts as reading: an optional key is known
  return node_[std::string(key)].IsDefined() && !node_[std::string(key)].IsNull();
}

YAML::Node Reader::lookup(std::string_view key, bool required) const {
  doc_->read_paths.insert(child_path(key));
  YAML::Node n = node_[std::string(key)];
  if (required && (!n.IsDefined() || n.IsNull())) {
    throw ConfigError(doc_->source, line_of(node_), child_path(key),
                      "missing required key" +
                          (path_.empty() ? std::string() : " in section '" + path_ + "'"));
  }
  return n;
}

template <typename T>
T Reader::convert(const YAML::Node& n, const std::string& path, Range<T> range,
                  std::string_view unit) const {
  const std::string unit_text = unit.empty() ? "" : fmt::format(" [{}]", unit);
  if (!n.IsScalar()) {
    throw ConfigError(doc_->source, line_of(n), path,
                      fmt::format("expected {}{}, got {}", type_name<T>(), unit_text, describe(n)));
  }
  T value{};
  bool ok = true;
  if constexpr (std::is_same_v<T, bool>) {
    ok = YAML::convert<bool>::decode(n, value);
  } else if constexpr (std::is_same_v<T, std::string>) {
    value = n.Scalar();
  } else if constexpr (std::is_integral_v<T>) {
    // yaml-cpp accepts "1.5" for int by truncation on some paths; parse strictly ourselves.
    const std::string& s = n.Scalar();
    try {
      std::size_t used = 0;
      if constexpr (std::is_unsigned_v<T>) {
        if (!s.empty() && s[0] == '-') throw std::invalid_argument("negative");
        const unsigned long long v = std::stoull(s, &used, 0);
        ok = used == s.size() && v <= std::numeric_limits<T>::max();
        value = static_cast<T>(v);
      } else {
        const long long v = std::stoll(s, &used, 0);
        ok = used == s.size() && v >= std::numeric_limits<T>::lowest() &&
             v <= std::numeric_limits<T>::max();
        value = static_cast<T>(v);
      }
    } catch (const std::exception&) {
      ok = false;
    }
  } else {
    ok = YAML::convert<T>::decode(n, value) && std::isfinite(static_cast<double>(value));
  }
  if (!ok) {
    throw ConfigError(doc_->source, line_of(n), path,
                      fmt::format("expected {}{}, got {}", type_name<T>(), unit_text, describe(n)));
  }
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    if (value < range.min || value > range.max) {
      throw ConfigError(doc_->source, line_of(n), path,
                        fmt::format("value {}{} is out of range: expected {} in [{}, {}]",
                                    number(value), unit_text, type_name<T>(), number(range.min),
                                    number(range.max)));
    }
  }
  return value;
}

template <typename T>
T Reader::required(std::string_view key, Range<T> range, std::string_view unit) const {
  return convert<T>(lookup(key, true), child_path(key), range, unit);
}

template <typename T>
T Reader::optional(std::string_view key, T fallback, Range<T> range, std::string_view unit) const {
  YAML::Node n = lookup(key, false);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  return convert<T>(n, child_path(key), range, unit);
}

std::string Reader::choice(std::string_view key, const std::vector<std::string>& allowed) const {
  const std::string v = required<std::string>(key);
  for (const auto& a : allowed)
    if (a == v) return v;
  fail(key, fmt::format("'{}' is not one of: {}", v, fmt::join(allowed, ", ")));
}

std::string Reader::choice(std::string_view key, const std::vector<std::string>& allowed,
                           std::string fallback) const {
  if (!has(key)) return fallback;
  return choice(key, allowed);
}

template <typename T>
std::vector<T> Reader::sequence(std::string_view key, std::size_t size, Range<T> range,
                                std::string_view unit) const {
  YAML::Node n = lookup(key, true);
  const std::string path = child_path(key);
  if (!n.IsSequence()) {
    throw ConfigError(doc_->source, line_of(n), path,
                      fmt::format("expected a sequence of {}, got {}", type_name<T>(), describe(n)));
  }
  if (size != 0 && n.size() != size) {
    throw ConfigError(doc_->source, line_of(n), path,
                      fmt::format("expected a sequence of {} elements, got {}", size, n.size()));
  }
  std::vector<T> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(convert<T>(n[i], fmt::format("{}[{}]", path, i), range, unit));
  }
  return out;
}

Reader Reader::section(std::string_view key) const {
  YAML::Node n = lookup(key, true);
  if (!n.IsMap()) {
    throw ConfigError(doc_->source, line_of(n), child_path(key),
                      "expected a mapping (a section of keys), got " + describe(n));
  }
  return Reader(doc_, n, child_path(key));
}

std::optional<Reader> Reader::optional_section(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return section(key);
}

std::vector<Reader> Reader::sections(std::string_view key) const {
  YAML::Node n = lookup(key, true);
  const std::string path = child_path(key);
  if (!n.IsSequence()) {
    throw ConfigError(doc_->source, line_of(n), path,
                      "expected a sequence of mappings, got " + describe(n));
  }
  std::vector<Reader> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string elem_path = fmt::format("{}[{}]", path, i);
    if (!n[i].IsMap()) {
      throw ConfigError(doc_->source, line_of(n[i]), elem_path,
                        "expected a mapping, got " + describe(n[i]));
    }
    doc_->read_paths.insert(elem_path);
    out.push_back(Reader(doc_, n[i], elem_path));
  }
  return out;
}

std::vector<Reader> Reader::optional_sections(std::string_view key) const {
  if (!has(key)) return {};
  return sections(key);
}

#define MMELOC_CONFIG_INSTANTIATE(T)                                                          \
  template T Reader::required<T>(std::string_view, Range<T>, std::string_view) const;         \
  template T Reader::optional<T>(std::string_view, T, Range<T>, std::string_view) const;      \
  template std::vector<T> Reader::sequence<T>(std::string_view, std::size_t, Range<T>,        \
                                              std::string_view) const;
MMELOC_CONFIG_INSTANTIATE(bool)
MMELOC_CONFIG_INSTANTIATE(int)
MMELOC_CONFIG_INSTANTIATE(unsigned)
MMELOC_CONFIG_INSTANTIATE(long)
MMELOC_CONFIG_INSTANTIATE(unsigned long)
MMELOC_CONFIG_INSTANTIATE(long long)
MMELOC_CONFIG_INSTANTIATE(unsigned long long)
MMELOC_CONFIG_INSTANTIATE(float)
MMELOC_CONFIG_INSTANTIATE(double)
MMELOC_CONFIG_INSTANTIATE(std::string)
#undef MMELOC_CONFIG_INSTANTIATE

// ---------------------------------------------------------------------------------------------

namespace {
std::shared_ptr<detail::Document> parse(const std::string& text, const std::string& source) {
  auto doc = std::make_shared<detail::Document>();
  doc->source = source;
  try {
    doc->root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, e.mark.is_null() ? 0 : e.mark.line + 1, "",
                      "not valid YAML: " + e.msg);
  }
  if (!doc->root.IsMap()) {
    throw ConfigError(source, 1, "",
                      "expected a mapping of keys at the top of the file, got " +
                          describe(doc->root));
  }
  return doc;
}

// Depth-first, in file order: the first key under `node` whose path nobody read.
void find_unread(const detail::Document& doc, const YAML::Node& node, const std::string& path) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      const std::string p = path.empty() ? key : path + "." + key;
      if (!doc.read_paths.count(p)) {
        throw ConfigError(doc.source, kv.first.Mark().line + 1, p,
                          "unknown key (misspelt, or not used by this program)");
      }
      find_unread(doc, kv.second, p);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string p = fmt::format("{}[{}]", path, i);
      // Scalar sequences are read whole; sequences of mappings element by element.
      if (node[i].IsMap() && doc.read_paths.count(p)) find_unread(doc, node[i], p);
    }
  }
}
}  // namespace

Document Document::load_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file, 0, "", "cannot open the configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  return Document(parse(ss.str(), file));
}

Document Document::load_string(const std::string& text, const std::string& source_name) {
  return Document(parse(text, source_name));
}

Reader Document::root() const { return Reader(doc_, doc_->root, ""); }

void Document::finish() const { find_unread(*doc_, doc_->root, ""); }

const std::string& Document::source_name() const { return doc_->source; }

}  // namespace mmeloc::config
