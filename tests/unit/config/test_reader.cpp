// GIVEN a YAML text WHEN a program reads it through the strict reader THEN every kind of mistake
// is reported with the file, the line, the key path and what was expected.
#include "mmeloc/config/reader.hpp"

#include <gtest/gtest.h>

#include <string>

using mmeloc::config::ConfigError;
using mmeloc::config::Document;
using mmeloc::config::Reader;

namespace {

struct Params {
  double window_ms = 0;
  int cells = 0;
  std::string mode;
  bool enabled = false;
  std::vector<double> t_m;
  double gain = 0;
};

Params parse(const Reader& r) {
  Params p;
  p.window_ms = r.required<double>("window_ms", {0.1, 100.0}, "ms");
  const auto grid = r.section("grid");
  p.cells = grid.required<int>("cells", {1, 64});
  p.mode = grid.choice("mode", {"fast", "exact"});
  p.enabled = r.optional<bool>("enabled", true);
  p.t_m = r.sequence<double>("t_m", 3, {-10.0, 10.0}, "m");
  p.gain = r.optional<double>("gain", 2.5, {0.0, 10.0});
  return p;
}

// Parses `text` fully (values + unknown-key check); returns the error message, or "" if none.
std::string error_of(const std::string& text) {
  try {
    Document doc = Document::load_string(text, "svc.yaml");
    parse(doc.root());
    doc.finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kGood =
    "window_ms: 1.5\n"
    "grid:\n"
    "  cells: 8\n"
    "  mode: exact\n"
    "t_m: [0.1, -0.2, 3]\n";

}  // namespace

TEST(ConfigReader, GivenValidFileWhenReadThenValuesAndDefaultsAreReturned) {
  Document doc = Document::load_string(kGood, "svc.yaml");
  const Params p = parse(doc.root());
  EXPECT_NO_THROW(doc.finish());
  EXPECT_DOUBLE_EQ(p.window_ms, 1.5);
  EXPECT_EQ(p.cells, 8);
  EXPECT_EQ(p.mode, "exact");
  EXPECT_TRUE(p.enabled);  // default
  EXPECT_DOUBLE_EQ(p.gain, 2.5);  // default
  ASSERT_EQ(p.t_m.size(), 3u);
  EXPECT_DOUBLE_EQ(p.t_m[1], -0.2);
}

TEST(ConfigReader, GivenMissingKeyThenErrorNamesKeyPathAndLine) {
  const std::string e = error_of("window_ms: 1.5\ngrid:\n  mode: fast\nt_m: [0, 0, 0]\n");
  EXPECT_EQ(e, "svc.yaml:3: key 'grid.cells': missing required key in section 'grid'");
}

TEST(ConfigReader, GivenWrongTypeThenErrorSaysWhatWasExpected) {
  const std::string e = error_of(
      "window_ms: fast\ngrid:\n  cells: 8\n  mode: exact\nt_m: [0, 0, 0]\n");
  EXPECT_EQ(e, "svc.yaml:1: key 'window_ms': expected a number [ms], got 'fast'");
}

TEST(ConfigReader, GivenFractionForIntegerThenRejected) {
  const std::string e = error_of(
      "window_ms: 1\ngrid:\n  cells: 8.5\n  mode: exact\nt_m: [0, 0, 0]\n");
  EXPECT_EQ(e, "svc.yaml:3: key 'grid.cells': expected an integer, got '8.5'");
}

TEST(ConfigReader, GivenOutOfRangeValueThenErrorGivesTheRange) {
  const std::string e = error_of(
      "window_ms: 250\ngrid:\n  cells: 8\n  mode: exact\nt_m: [0, 0, 0]\n");
  EXPECT_EQ(e,
            "svc.yaml:1: key 'window_ms': value 250 [ms] is out of range: expected a number in "
            "[0.1, 100]");
}

TEST(ConfigReader, GivenUnknownKeyThenErrorNamesIt) {
  const std::string e = error_of(std::string(kGood) + "grdi_cells: 4\n");
  EXPECT_EQ(e, "svc.yaml:6: key 'grdi_cells': unknown key (misspelt, or not used by this program)");
}

TEST(ConfigReader, GivenUnknownNestedKeyThenErrorNamesFullPath) {
  const std::string e = error_of(
      "window_ms: 1\ngrid:\n  cells: 8\n  mode: exact\n  colour: red\nt_m: [0, 0, 0]\n");
  EXPECT_EQ(e, "svc.yaml:5: key 'grid.colour': unknown key (misspelt, or not used by this program)");
}

TEST(ConfigReader, GivenChoiceOutsideAllowedThenErrorListsChoices) {
  const std::string e = error_of(
      "window_ms: 1\ngrid:\n  cells: 8\n  mode: quick\nt_m: [0, 0, 0]\n");
  EXPECT_EQ(e, "svc.yaml:4: key 'grid.mode': 'quick' is not one of: fast, exact");
}

TEST(ConfigReader, GivenSequenceOfWrongLengthThenRejected) {
  const std::string e = error_of("window_ms: 1\ngrid:\n  cells: 8\n  mode: exact\nt_m: [0, 0]\n");
  EXPECT_EQ(e, "svc.yaml:5: key 't_m': expected a sequence of 3 elements, got 2");
}

TEST(ConfigReader, GivenSequenceElementOutOfRangeThenIndexIsNamed) {
  const std::string e =
      error_of("window_ms: 1\ngrid:\n  cells: 8\n  mode: exact\nt_m: [0, 11, 0]\n");
  EXPECT_EQ(e,
            "svc.yaml:5: key 't_m[1]': value 11 [m] is out of range: expected a number in [-10, "
            "10]");
}

TEST(ConfigReader, GivenScalarWhereSectionExpectedThenRejected) {
  const std::string e = error_of("window_ms: 1\ngrid: 3\nt_m: [0, 0, 0]\n");
  EXPECT_EQ(e, "svc.yaml:2: key 'grid': expected a mapping (a section of keys), got '3'");
}

TEST(ConfigReader, GivenBrokenYamlThenParseErrorHasLine) {
  const std::string e = error_of("window_ms: 1\ngrid: [1, 2\n");
  EXPECT_NE(e.find("svc.yaml:"), std::string::npos);
  EXPECT_NE(e.find("not valid YAML"), std::string::npos);
}

TEST(ConfigReader, GivenNonMappingTopThenRejected) {
  const std::string e = error_of("- 1\n- 2\n");
  EXPECT_EQ(e, "svc.yaml:1: expected a mapping of keys at the top of the file, got a sequence");
}

TEST(ConfigReader, GivenMissingFileThenErrorNamesFile) {
  try {
    Document::load_file("/nonexistent/dir/svc.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/dir/svc.yaml: cannot open the configuration file");
  }
}

TEST(ConfigReader, GivenWrongVersionThenLoadRejectsIt) {
  const std::string path = ::testing::TempDir() + "/versioned.yaml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("version: 2\nwindow_ms: 1\n", f);
    std::fclose(f);
  }
  try {
    mmeloc::config::load<double>(path, 1, [](const Reader& r) {
      return r.required<double>("window_ms");
    });
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "version");
    EXPECT_EQ(e.problem(), "expected version 1, got 2");
    EXPECT_EQ(e.line(), 1);
  }
}

TEST(ConfigReader, GivenNegativeValueForUnsignedThenRejected) {
  Document doc = Document::load_string("seed: -3\n", "s.yaml");
  EXPECT_THROW(doc.root().required<std::uint64_t>("seed"), ConfigError);
}

TEST(ConfigReader, GivenSequenceOfSectionsThenEachElementIsCheckedForUnknownKeys) {
  Document doc = Document::load_string("items:\n  - a: 1\n  - a: 2\n    b: 3\n", "s.yaml");
  for (const auto& item : doc.root().sections("items")) item.required<int>("a");
  try {
    doc.finish();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "items[1].b");
    EXPECT_EQ(e.line(), 4);
  }
}
