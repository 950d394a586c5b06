#include "common/yaml_reader.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>

namespace erc::yaml {
namespace {

// The value of `k` in the one-line document "k: VALUE".
Node value_of(const std::string& value) {
  const Node root = parse_document("k: " + value + "\n", "t.yaml");
  return root.entries.at(0).value;
}

std::string error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

struct ReadCase {
  const char* name;
  std::string value;
  std::function<void(const Node&)> read;
  std::string message;  // "" when the read succeeds
};

const std::vector<ReadCase>& read_cases() {
  static const std::vector<ReadCase> cases = {
      {"number", "2.5", [](const Node& n) { EXPECT_EQ(as_number(n, "k"), 2.5); }, ""},
      {"number_with_plus", "+1e3", [](const Node& n) { EXPECT_EQ(as_number(n, "k"), 1000.0); }, ""},
      {"number_found_word", "abc", [](const Node& n) { as_number(n, "k"); },
       "t.yaml:1: k: expected a number, found \"abc\""},
      {"number_found_quoted", "\"2\"", [](const Node& n) { as_number(n, "k"); },
       "t.yaml:1: k: expected a number, found \"2\""},
      {"number_found_sequence", "[1]", [](const Node& n) { as_number(n, "k"); },
       "t.yaml:1: k: expected a number, found a sequence [1]"},
      {"number_found_null", "", [](const Node& n) { as_number(n, "k"); }, "t.yaml:1: k: expected a number, found null"},
      {"number_not_positive", "0", [](const Node& n) { as_number(n, "k", kPositive); },
       "t.yaml:1: k: expected a number > 0, found 0"},
      {"number_negative", "-0.5", [](const Node& n) { as_number(n, "k", kNonNegative); },
       "t.yaml:1: k: expected a number >= 0, found -0.5"},
      {"number_not_above_bound", "2", [](const Node& n) { as_number(n, "k", greater(2)); },
       "t.yaml:1: k: expected a number > 2, found 2"},
      {"number_above_upper", "1.5", [](const Node& n) { as_number(n, "k", above_at_most(0, 1)); },
       "t.yaml:1: k: expected a number in (0, 1], found 1.5"},
      {"number_at_upper", "1", [](const Node& n) { EXPECT_EQ(as_number(n, "k", above_at_most(0, 1)), 1.0); }, ""},
      {"bool", "False", [](const Node& n) { EXPECT_FALSE(as_bool(n, "k")); }, ""},
      {"bool_found_yes", "yes", [](const Node& n) { as_bool(n, "k"); },
       "t.yaml:1: k: expected true or false, found \"yes\""},
      {"string_found_mapping", "{a: 1}", [](const Node& n) { as_string(n, "k"); },
       "t.yaml:1: k: expected a string, found a mapping {a: 1}"},
      {"choice", "b", [](const Node& n) { EXPECT_EQ(as_choice(n, "k", {"a", "b"}), 1u); }, ""},
      {"choice_unknown", "c", [](const Node& n) { as_choice(n, "k", {"a", "b"}); },
       "t.yaml:1: k: expected one of a, b, found \"c\""},
      {"int_fraction", "2.5", [](const Node& n) { as_int(n, "k", 1, 10, "a count from 1 to 10"); },
       "t.yaml:1: k: expected a count from 1 to 10, found 2.5"},
      {"int_too_big", "11", [](const Node& n) { as_int(n, "k", 1, 10, "a count from 1 to 10"); },
       "t.yaml:1: k: expected a count from 1 to 10, found 11"},
      {"uint64_negative", "-1", [](const Node& n) { as_uint64(n, "k"); },
       "t.yaml:1: k: expected a non-negative integer, found -1"},
      {"string_list_of_one", "a", [](const Node& n) { EXPECT_EQ(as_string_list(n, "k", "names", "a name").size(), 1u); },
       ""},
      {"string_list_found_mapping", "{a: 1}", [](const Node& n) { as_string_list(n, "k", "a list of names", "a name"); },
       "t.yaml:1: k: expected a list of names, found a mapping {a: 1}"},
      {"string_list_item_not_scalar", "[a, [b]]",
       [](const Node& n) { as_string_list(n, "k", "a list of names", "a name"); },
       "t.yaml:1: k[1]: expected a name, found a sequence [b]"},
      {"point3_too_short", "[1]", [](const Node& n) { as_point3(n, "k"); },
       "t.yaml:1: k: expected a point [x, y] or [x, y, z], found a sequence [1]"},
      {"point3_bad_coordinate", "[1, y]", [](const Node& n) { as_point3(n, "k"); },
       "t.yaml:1: k[1]: expected a number, found \"y\""},
      {"point2_with_z", "[1, 2, 3]", [](const Node& n) { as_point2(n, "k"); },
       "t.yaml:1: k: expected a point [x, y], found a sequence [1, 2, 3]"},
      {"interval_reversed", "[2, 1]", [](const Node& n) { as_interval(n, "k"); },
       "t.yaml:1: k: expected [min, max] with min < max, found [2, 1]"},
      {"mapping_unknown_key", "{a: 1, c: 2}", [](const Node& n) { MapView(n, "k", {"a", "b"}); },
       "t.yaml:1: k.c: expected one of a, b, found c"},
      {"mapping_found_scalar", "5", [](const Node& n) { MapView(n, "k", {"a", "b"}); },
       "t.yaml:1: k: expected a mapping of a, b, found \"5\""},
      {"mapping_missing_key", "{a: 1}", [](const Node& n) { MapView(n, "k", {"a", "b"}).need("b", "a number"); },
       "t.yaml:1: k.b: expected a number, found nothing"},
      {"mapping_null_is_empty", "", [](const Node& n) { EXPECT_EQ(MapView(n, "k", {"a"}).find("a"), nullptr); }, ""},
  };
  return cases;
}

class YamlReadTest : public ::testing::TestWithParam<ReadCase> {};

TEST_P(YamlReadTest, ReadsOrFailsWithTheExactMessage) {
  const ReadCase& c = GetParam();
  const Node n = value_of(c.value);
  EXPECT_EQ(error_of([&] { c.read(n); }), c.message);
}

INSTANTIATE_TEST_SUITE_P(YamlReader, YamlReadTest, ::testing::ValuesIn(read_cases()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(YamlReader, DocumentErrorsNameTheLine) {
  EXPECT_EQ(error_of([] { parse_document("a: 1\n---\nb: 2\n", "t.yaml"); }),
            "t.yaml:3: yaml: expected one YAML document, found 2 documents");
  EXPECT_EQ(error_of([] { parse_document("a: [1,\n", "t.yaml"); }).substr(0, 47),
            "t.yaml:2: yaml: expected valid YAML, found a sy");
  EXPECT_EQ(error_of([] {
              const Node root = parse_document("a: 1\nb: 2\na: 3\n", "t.yaml");
              MapView(root, "", {"a", "b"});
            }),
            "t.yaml:3: a: expected each key at most once, found a again (first on line 1)");
  EXPECT_EQ(error_of([] { parse_file("/nonexistent-dir/x.yaml"); }),
            "/nonexistent-dir/x.yaml: cannot read: No such file or directory");
}

TEST(YamlReader, EmptyDocumentIsAnEmptyMappingOnLineOne) {
  const Node root = parse_document("", "t.yaml");
  EXPECT_EQ(root.kind, Node::Kind::kMap);
  EXPECT_EQ(root.loc.line, 1);
}

TEST(YamlReader, LinesFollowTheDocument) {
  const Node root = parse_document("a:\n  b: 1\n  c:\n    - 2\n    - 3\n", "t.yaml");
  const Node& a = root.entries.at(0).value;
  EXPECT_EQ(a.entries.at(0).key_loc.line, 2);
  EXPECT_EQ(a.entries.at(1).value.items.at(1).loc.line, 5);
  EXPECT_EQ(a.entries.at(1).value.items.at(1).text, "3");
}

TEST(YamlReader, OverridesReplaceOrCreateAtTheirPath) {
  Node root = parse_document("a: {b: [1, 2]}\n", "t.yaml");
  apply_override(root, "a.b[1]=5");
  apply_override(root, "c.d=x");
  EXPECT_EQ(root.entries.at(0).value.entries.at(0).value.items.at(1).text, "5");
  EXPECT_EQ(root.entries.at(0).value.entries.at(0).value.items.at(1).loc.origin, "--set a.b[1]=5");
  EXPECT_EQ(root.entries.at(1).key, "c");
  EXPECT_EQ(root.entries.at(1).value.entries.at(0).value.text, "x");
  EXPECT_EQ(error_of([&] { apply_override(root, "a.b[3]=1"); }),
            "--set a.b[3]=1: a.b[3]: expected an index up to 2 (2 adds an item), found 3");
  // One past the end adds an item; a list that is not there starts empty.
  apply_override(root, "a.b[2]=7");
  EXPECT_EQ(root.entries.at(0).value.entries.at(0).value.items.at(2).text, "7");
  apply_override(root, "e[0].f=1");
  const Node& e = root.entries.at(2).value;
  EXPECT_EQ(e.kind, Node::Kind::kSequence);
  EXPECT_EQ(e.items.at(0).entries.at(0).key, "f");
  EXPECT_EQ(error_of([&] { apply_override(root, "a.b"); }), "--set a.b: a.b: expected key=value, found no \"=\"");
}

// A default goes under the document: it fills only what the document does not give.
TEST(YamlReader, DefaultsFillOnlyWhatTheDocumentDoesNotGive) {
  Node root = parse_document("a: {b: 1}\nl: [x]\ns: 3\nn:\n", "t.yaml");
  const Loc at{"presets.yaml", 7};
  apply_default(root, "a.b=2", at);     // given: stays
  apply_default(root, "a.c=4", at);     // added, located at the preset's line
  apply_default(root, "l[0].z=1", at);  // a list the document gives is its own
  apply_default(root, "s.t=1", at);     // a value on the way that is no mapping: the document's
  apply_default(root, "n.m=5", at);     // an empty section is filled
  apply_default(root, "new[0].k=6", at);
  EXPECT_EQ(flow_text(root), "{a: {b: 1, c: 4}, l: [x], s: 3, n: {m: 5}, new: [{k: 6}]}");
  const Node& c = root.entries.at(0).value.entries.at(1).value;
  EXPECT_EQ(c.loc.origin, "presets.yaml");
  EXPECT_EQ(c.loc.line, 7);
  EXPECT_EQ(root.entries.at(0).value.entries.at(1).key_loc.line, 7);
  EXPECT_EQ(error_of([&] { apply_default(root, "x", at); }), "presets.yaml:7: x: expected key=value, found no \"=\"");
}

// flow_text gives back what the document gave: a value kept as given reads back the same.
TEST(YamlReader, FlowTextReadsBackToTheSameNode) {
  for (const std::string value : {"1.50", "-3e-05", "word", "two words", "\"quoted\"", "\"a, b\"", "'x: y'", "[1, [2, c]]",
                                  "{k: v, \"odd key\": [a]}", "[]", "{}", "\"\"", "null", "~", "!!str 5", "\"line\\nbreak\"",
                                  "a#b", "\"#c\"", "\"- x\"", "-1"}) {
    SCOPED_TRACE(value);
    const Node n = value_of(value);
    const std::string text = flow_text(n);
    const Node back = value_of(text);
    EXPECT_EQ(flow_text(back), text);
    EXPECT_EQ(back.kind, n.kind);
    EXPECT_EQ(back.text, n.text);
  }
  EXPECT_EQ(flow_text(value_of("[1, \"b, c\", {k: x}]")), "[1, \"b, c\", {k: x}]");
  EXPECT_EQ(flow_text(value_of("plain words")), "plain words");
}

TEST(YamlReader, RangeTextForTables) {
  EXPECT_EQ(kAny.text(), "");
  EXPECT_EQ(kPositive.text(), "> 0");
  EXPECT_EQ(at_least(0.5).text(), ">= 0.5");
  EXPECT_EQ(above_at_most(0, 1).text(), "(0, 1]");
}

}  // namespace
}  // namespace erc::yaml

namespace erc::yaml {
namespace {

TEST(YamlLimits, ErrorLinesShowControlBytesEscaped) {
  // A key holding a terminal escape sequence (clear screen) and a C1 control, and a value that
  // is no UTF-8: the message shows them as text, so printing it cannot drive the terminal.
  const std::string msg = error_of([] { parse_document("\"k\x1b[2J\xc2\x9b\": [1\n", "t.yaml"); });
  EXPECT_EQ(msg.find('\x1b'), std::string::npos) << msg;
  EXPECT_EQ(printable("a\x1b[2Jb\xc2\x9b" "c\xff" "d\nde\xc3\xa9"), "a\\x1b[2Jb\\xc2\\x9bc\\xffd de\xc3\xa9");
  EXPECT_EQ(printable("plain text, caf\xc3\xa9 \xe2\x82\xac"), "plain text, caf\xc3\xa9 \xe2\x82\xac");
  const std::string found = error_of([] { as_number(value_of("\"\\e]0;owned\\a\""), "k"); });
  EXPECT_EQ(found, "t.yaml:1: k: expected a number, found \"\\x1b]0;owned\\x07\"") << found;
}

// yaml-cpp 0.7's LoadAll never returned on this input, taking memory without end (found by
// fuzz_scenario): the reader counts the documents itself and stops.
TEST(YamlLimits, AnInputThatMadeTheYamlLibraryLoopForEverIsRefused) {
  EXPECT_EQ(error_of([] { parse_document(",atlufs", "t.yaml"); }),
            "t.yaml:1: yaml: expected one YAML document, found at least 16 documents");
}

TEST(YamlLimits, AliasBombIsRefusedBeforeItExpands) {
  // Each level doubles the last: 2^30 values once expanded, from a few hundred bytes.
  std::string anchored = "a0: &r0 [x, x]\n";
  for (int i = 1; i <= 30; ++i) {
    const std::string prev = "*r" + std::to_string(i - 1);
    anchored += "a" + std::to_string(i) + ": &r" + std::to_string(i) + " [" + prev + ", " + prev + "]\n";
  }
  EXPECT_LT(anchored.size(), 1200u);
  const std::string msg = error_of([&] { parse_document(anchored, "bomb.yaml"); });
  EXPECT_NE(msg.find("expected at most 1000000 values in a document (aliases expanded), found more"), std::string::npos)
      << msg;
}

// An alias inside the node it names: yaml-cpp builds a cycle, which the copy followed until the
// stack overflowed (found by fuzz_faults, from the input below).
TEST(YamlLimits, ASelfReferringAliasIsRefused) {
  const std::string msg = error_of([] { parse_document("&a\n  k: *a\n", "cycle.yaml"); });
  EXPECT_NE(msg.find("expected at most 64 levels of nesting (aliases expanded), found more"), std::string::npos) << msg;
  const std::string fuzzed = "&&&&\n  se&&&&&&&&&&&&&&&: *&&&\n  e&&?&&}&&&&&&&&&&&: &&&&\n  seed: 7\n  &&&&&&&&&f";
  const std::string fuzzed_msg = error_of([&] { parse_document(fuzzed, "fuzzed.yaml"); });
  EXPECT_NE(fuzzed_msg.find("fuzzed.yaml"), std::string::npos) << fuzzed_msg;
}

// Nesting that deep is still read.
TEST(YamlLimits, SixtyFourLevelsAreRead) {
  std::string doc;
  for (int i = 0; i < 64; ++i) doc += "[";
  doc += "x";
  for (int i = 0; i < 64; ++i) doc += "]";
  EXPECT_NO_THROW(parse_document(doc, "deep.yaml"));
}

}  // namespace
}  // namespace erc::yaml
