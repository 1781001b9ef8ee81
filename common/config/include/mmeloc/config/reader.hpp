#pragma once
// Strict YAML configuration reading: every key a program reads is declared with its type, unit and
// range; a missing key, a wrong type, an out-of-range value or a key nobody reads is an error that
// names the file, the line, the key path and what was expected.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace mmeloc::config {

/// Thrown for any problem with a configuration file. what() is the complete, printable message:
/// "<file>:<line>:<column>: key '<a.b.c>': <problem>".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string key_path, std::string problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based; 0 when unknown (e.g. the file is missing)
  const std::string& key_path() const { return key_path_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string key_path_;
  std::string problem_;
};

/// Closed interval [min, max] a numeric value must lie in.
template <typename T>
struct Range {
  T min = std::numeric_limits<T>::lowest();
  T max = std::numeric_limits<T>::max();
};

namespace detail {
struct Document;  // shared by every Reader of one file: source name and the keys read so far
}

/// A view on one YAML mapping of a configuration document. Readers are cheap to copy.
///
/// Usage, one parse function per Params struct:
///   Params p;
///   p.window_ms = r.required<double>("window_ms", {0.1, 100.0}, "ms");
///   p.seed      = r.optional<std::uint64_t>("seed", 1);
/// and, once the whole file has been read, Document::finish() reports keys nobody read.
class Reader {
 public:
  /// Required scalar of type T (bool, integers, floating point, std::string).
  template <typename T>
  T required(std::string_view key, Range<T> range = {}, std::string_view unit = "") const;

  /// Scalar with a default used only when the key is absent (a present key is still checked).
  template <typename T>
  T optional(std::string_view key, T fallback, Range<T> range = {},
             std::string_view unit = "") const;

  /// Required string that must be one of `allowed`.
  std::string choice(std::string_view key, const std::vector<std::string>& allowed) const;
  std::string choice(std::string_view key, const std::vector<std::string>& allowed,
                     std::string fallback) const;

  /// Required fixed- or free-length sequence of scalars (size 0 = any length).
  template <typename T>
  std::vector<T> sequence(std::string_view key, std::size_t size = 0, Range<T> range = {},
                          std::string_view unit = "") const;

  /// Required nested mapping.
  Reader section(std::string_view key) const;
  /// Nested mapping that may be absent.
  std::optional<Reader> optional_section(std::string_view key) const;
  /// Required sequence of mappings (each element a Reader).
  std::vector<Reader> sections(std::string_view key) const;
  /// Sequence of mappings that may be absent (empty then).
  std::vector<Reader> optional_sections(std::string_view key) const;

  bool has(std::string_view key) const;
  /// Dotted path of this mapping from the document root ("" for the root).
  const std::string& path() const { return path_; }
  /// Error located at `key` of this mapping (or at the mapping itself when key is empty).
  [[noreturn]] void fail(std::string_view key, const std::string& problem) const;

 private:
  friend class Document;
  Reader(std::shared_ptr<detail::Document> doc, YAML::Node node, std::string path);
  YAML::Node lookup(std::string_view key, bool required) const;
  std::string child_path(std::string_view key) const;
  int line_of(const YAML::Node& n) const;
  template <typename T>
  T convert(const YAML::Node& n, const std::string& path, Range<T> range,
            std::string_view unit) const;

  std::shared_ptr<detail::Document> doc_;
  YAML::Node node_;
  std::string path_;
};

/// One configuration file (or in-memory text, for tests).
class Document {
 public:
  /// Parses `file`; throws ConfigError if it cannot be read or is not YAML, or its top is not a
  /// mapping.
  static Document load_file(const std::string& file);
  /// Parses `text`, reporting errors under the name `source_name`.
  static Document load_string(const std::string& text, const std::string& source_name);

  Reader root() const;
  /// Throws ConfigError naming the first key (in file order) that no Reader asked for.
  void finish() const;
  const std::string& source_name() const;

 private:
  explicit Document(std::shared_ptr<detail::Document> doc) : doc_(std::move(doc)) {}
  std::shared_ptr<detail::Document> doc_;
};

/// Every service's YAML starts with `version: <n>`; the parse function sees the rest.
/// Loads `file`, checks the version equals `expected_version`, runs `parse`, checks no unknown key.
template <typename Params>
Params load(const std::string& file, int expected_version,
            const std::function<Params(const Reader&)>& parse) {
  Document doc = Document::load_file(file);
  Reader r = doc.root();
  const int version = r.required<int>("version", {1, 1000});
  if (version != expected_version) {
    r.fail("version", "expected version " + std::to_string(expected_version) + ", got " +
                          std::to_string(version));
  }
  Params p = parse(r);
  doc.finish();
  return p;
}

}  // namespace mmeloc::config
