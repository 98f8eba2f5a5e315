// The one JSON reader: lines and columns of values, one-line errors naming the
// file, line and key path, typed getters, unknown keys and the version check.
// Expected lines and columns are counted by hand from the texts below.
#include "engine/core/json_reader.h"

#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

// The message of the UserError `f` throws ("(no error)" when none); every
// message is one line.
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const UserError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
    return m;
  }
  return "(no error)";
}

std::string ParseError(const std::string& text) {
  return ErrorOf([&] { JsonDocument::Parse(text, "f.json"); });
}

JsonValue Root(const std::string& text) { return JsonDocument::Parse(text, "f.json").root(); }

// line 3: 4 spaces, "distance": (10 characters), a space: the value is column 17
const char* kNested =
    "{\n"
    "  \"camera\": {\n"
    "    \"distance\": \"far\"\n"
    "  },\n"
    "  \"objects\": [\n"
    "    {\"size\": [1, 2, 3]},\n"
    "    {\"size\": [1,\n"
    "              \"two\"]}\n"
    "  ]\n"
    "}\n";

TEST(JsonReader, NestedKeysAndArrayElementsKnowTheirLine) {
  const JsonValue top = Root(kNested);
  EXPECT_EQ(top.line(), 1);
  const JsonValue distance = top.get("camera").get("distance");
  EXPECT_EQ(distance.line(), 3);
  EXPECT_EQ(distance.column(), 17);
  EXPECT_EQ(distance.keyPath(), "camera.distance");
  EXPECT_EQ(ErrorOf([&] { top.get("camera").number("distance"); }),
            "f.json: line 3: camera.distance: expected a number, got string \"far\"");
  const JsonValue objects = top.get("objects");
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].get("size").line(), 6);
  EXPECT_EQ(objects[1].get("size")[1].line(), 8);
  EXPECT_EQ(objects[1].get("size")[1].column(), 15);
  EXPECT_EQ(ErrorOf([&] { objects[1].vector3("size", Eigen::Vector3d::Zero()); }),
            "f.json: line 7: objects[1].size: expected 3 numbers, got 2");
  EXPECT_EQ(ErrorOf([&] { objects[1].get("size").asNumbers(); }),
            "f.json: line 8: objects[1].size[1]: expected a number, got string \"two\"");
  EXPECT_EQ(objects[0].vector3("size", Eigen::Vector3d::Zero()), Eigen::Vector3d(1, 2, 3));
}

TEST(JsonReader, CrlfFilesCountLinesAndColumnsTheSame) {
  std::string crlf;
  for (const char* c = kNested; *c; ++c) crlf += *c == '\n' ? std::string("\r\n") : std::string(1, *c);
  const JsonValue top = Root(crlf);
  EXPECT_EQ(top.get("camera").get("distance").line(), 3);
  EXPECT_EQ(top.get("camera").get("distance").column(), 17);
  EXPECT_EQ(top.get("objects")[1].get("size")[1].line(), 8);
  EXPECT_EQ(top.get("objects")[1].get("size")[1].column(), 15);
  EXPECT_THAT(ParseError("{\"a\": 1,\r\n \"b\": ,}\r\n"), StartsWith("f.json: line 2, column 7: invalid JSON: "));
}

TEST(JsonReader, ParseErrorsNameLineAndColumn) {
  // line 2 is ` "b": ,}`: the ',' where a value should be is column 7
  EXPECT_THAT(ParseError("{\"a\": 1,\n \"b\": ,}"), StartsWith("f.json: line 2, column 7: invalid JSON: "));
  EXPECT_THAT(ParseError("{\"a\": 1,\n \"b\": ,}"), HasSubstr("; check commas, quotes and brackets"));
  // two commas: the second is column 15
  EXPECT_THAT(ParseError("{\"format\": \"teachbench-dmp\",\n \"version\": 1,,}"),
              StartsWith("f.json: line 2, column 15: invalid JSON"));
  // columns count characters: "ä" is two bytes, one column; x is column 7
  EXPECT_THAT(ParseError("{\"\xC3\xA4\": x}"), StartsWith("f.json: line 1, column 7: invalid JSON"));
  EXPECT_THAT(ParseError("{\"a\": [1, 2"), HasSubstr("unexpected end of the text"));
  // the column of the start of the bad token: a misspelt literal, a misplaced string
  EXPECT_THAT(ParseError("{not json"), StartsWith("f.json: line 1, column 2: invalid JSON: invalid literal"));
  EXPECT_THAT(ParseError("{\"a\": tru }"), StartsWith("f.json: line 1, column 7: invalid JSON: invalid literal"));
  EXPECT_THAT(ParseError("{\"a\": 1 \"b\"}"), StartsWith("f.json: line 1, column 9: invalid JSON: unexpected string"));
  EXPECT_THAT(ParseError("{\"a\":\n  oops}"), Not(HasSubstr("last read")));
  EXPECT_THAT(ParseError("{\"a\": 1} x"), StartsWith("f.json: line 1, column 10: invalid JSON"));
  EXPECT_EQ(ParseError(" \n "), "f.json: is empty; expected JSON text");
  // a control character inside a string: still one line (ErrorOf checks)
  EXPECT_THAT(ParseError("{\"a\": \"x\ny\"}"), StartsWith("f.json: line 1, column 9: invalid JSON"));
  // a byte order mark is skipped and not counted as a column
  EXPECT_EQ(Root("\xEF\xBB\xBF{\"a\": 1}").get("a").column(), 7);
  // a hint replaces the default advice
  JsonParseOptions o;
  o.hint = "the file is damaged";
  EXPECT_THAT(ErrorOf([&] { JsonDocument::Parse("{", "m.json", o); }), HasSubstr("; the file is damaged"));
}

TEST(JsonReader, NumbersOutOfRangeAreAnErrorNamingTheLine) {
  // line 3 is `  "mass": 1e999,`: the number starts at column 11
  const std::string text = "{\n  \"a\": 1,\n  \"mass\": 1e999,\n  \"b\": 2\n}";
  EXPECT_THAT(ParseError(text), StartsWith("f.json: line 3, column 11: mass: the number 1e999 is out of range"));
  EXPECT_THAT(ParseError("[1, -1e400]"), StartsWith("f.json: line 1, column 5: [1]: the number -1e400 is out of range"));
  EXPECT_THAT(ParseError("{\"o\": {\"p\": [0, 1E+999]}}"), HasSubstr("o.p[1]: the number 1E+999 is out of range"));
  // the largest finite double and tiny numbers read fine
  EXPECT_EQ(Root("[1.7976931348623157e308]")[0].asNumber(), 1.7976931348623157e308);
  EXPECT_EQ(Root("[1e-400]")[0].asNumber(), 0.0);
}

TEST(JsonReader, NanAndInfinityAreNotNumbers) {
  EXPECT_EQ(ParseError("{\"a\": NaN}"), "f.json: line 1, column 7: a: NaN is not a JSON number; write a finite number");
  EXPECT_THAT(ParseError("{\"a\": [1, Infinity]}"), StartsWith("f.json: line 1, column 11: a[1]: Infinity is not"));
  EXPECT_THAT(ParseError("{\n\"a\": -Infinity}"), StartsWith("f.json: line 2, column 6: a: -Infinity is not"));
  EXPECT_THAT(ParseError("{\"a\": nan}"), StartsWith("f.json: line 1, column 7: a: nan is not"));
  EXPECT_THAT(ParseError("{\"a\": -inf}"), StartsWith("f.json: line 1, column 7: a: -inf is not"));
  // a misspelt literal is plain invalid JSON
  EXPECT_THAT(ParseError("{\"a\": ture}"), HasSubstr("invalid JSON"));
}

TEST(JsonReader, DuplicateKeysNameBothLines) {
  EXPECT_EQ(ParseError("{\n \"a\": 1,\n \"b\": 2,\n \"a\": 3\n}"),
            "f.json: line 4, column 2: a: duplicate key (first given on line 2); keep one of them");
  EXPECT_THAT(ParseError("{\"c\": {\"x\": 1,\n\"x\": 2}}"), StartsWith("f.json: line 2, column 1: c.x: duplicate key (first given on line 1)"));
  // a big object (indexed) and the same key in two objects
  std::string big = "{";
  for (int i = 0; i < 100; ++i) big += "\"k" + std::to_string(i) + "\": " + std::to_string(i) + ",\n";
  EXPECT_THAT(ParseError(big + "\"k42\": 0}"), StartsWith("f.json: line 101, column 1: k42: duplicate key (first given on line 43)"));
  EXPECT_EQ(Root(big + "\"k100\": 0}").size(), 101u);
  EXPECT_EQ(Root("[{\"a\": 1}, {\"a\": 2}]")[1].number("a"), 2.0);
}

TEST(JsonReader, WrongTypesSayWhatWasExpectedAndWhatCame) {
  const JsonValue top = Root("{\"s\": 3, \"n\": \"2\", \"b\": 1, \"o\": [1], \"v\": [1, 2], \"l\": [\"a\", 2], \"z\": null}");
  EXPECT_EQ(ErrorOf([&] { top.string("s"); }), "f.json: line 1: s: expected a string, got number 3");
  EXPECT_EQ(ErrorOf([&] { top.number("n", 0); }), "f.json: line 1: n: expected a number, got string \"2\"");
  EXPECT_EQ(ErrorOf([&] { top.boolean("b", false); }), "f.json: line 1: b: expected true or false, got number 1");
  EXPECT_EQ(ErrorOf([&] { top.get("o").string("x", ""); }), "f.json: line 1: o: expected an object, got array [1]");
  EXPECT_EQ(ErrorOf([&] { top.strings("l"); }), "f.json: line 1: l[1]: expected a string, got number 2");
  EXPECT_EQ(ErrorOf([&] { top.number("z"); }), "f.json: line 1: z: expected a number, got null");
  EXPECT_EQ(ErrorOf([&] { top.numbers("v", 3, 4); }), "f.json: line 1: v: expected 3 to 4 numbers, got 2");
  EXPECT_EQ(ErrorOf([&] { top.numbers("v", 3); }), "f.json: line 1: v: expected at least 3 numbers, got 2");
  EXPECT_EQ(ErrorOf([&] { top.get("missing"); }), "f.json: line 1: missing: missing; this key is required");
  EXPECT_EQ(ErrorOf([&] { top.number("t"); }), "f.json: line 1: t: missing; add \"t\": <number>");
  // fallbacks for missing keys, not for present ones
  EXPECT_EQ(top.string("none", "x"), "x");
  EXPECT_EQ(top.number("none", 2.5), 2.5);
  EXPECT_FALSE(top.find("none").valid());
  EXPECT_TRUE(top.has("z"));
  EXPECT_TRUE(top.get("z").isNull());
}

TEST(JsonReader, RangesAndWholeNumbers) {
  const JsonValue top = Root("{\"fov\": 200, \"k\": 2.5, \"n\": 3.0, \"big\": 1e30, \"neg\": -1, \"p\": 0}");
  EXPECT_EQ(ErrorOf([&] { top.number("fov", 60, 1, 170); }), "f.json: line 1: fov: must be in [1, 170], got 200");
  EXPECT_EQ(top.number("fov", 60, 1, 1000), 200.0);
  EXPECT_EQ(ErrorOf([&] { top.integer("k", 1, 1, 10); }), "f.json: line 1: k: expected a whole number, got number 2.5");
  EXPECT_EQ(top.integer("n", 1, 1, 10), 3);  // 3.0 is whole
  EXPECT_EQ(ErrorOf([&] { top.integer("big", 1, 1, 1000); }), "f.json: line 1: big: must be in [1, 1000], got 1e+30");
  EXPECT_EQ(ErrorOf([&] { top.integer("neg", 1, 1, INT64_MAX); }), "f.json: line 1: neg: must be >= 1, got -1");
  EXPECT_EQ(ErrorOf([&] { top.get("neg").asUnsigned(); }), "f.json: line 1: neg: expected a non-negative integer, got number -1");
  EXPECT_EQ(ErrorOf([&] { top.positive("p"); }), "f.json: line 1: p: must be > 0, got 0");
  EXPECT_EQ(Root("[18446744073709551615]")[0].asUnsigned(), 18446744073709551615ull);
  EXPECT_EQ(FormatJsonNumber(0.1), "0.1");
  EXPECT_EQ(FormatJsonNumber(1e6), "1000000");
  EXPECT_EQ(FormatJsonNumber(-2.5), "-2.5");
}

TEST(JsonReader, FinishRefusesUnknownKeysAndListsTheKnownOnes) {
  const JsonValue top = Root("{\n \"name\": \"a\",\n \"colour\": [1, 0, 0],\n \"inner\": {\"x\": 1, \"y\": 2}\n}");
  top.string("name", "");
  top.vector3("color", Eigen::Vector3d::Zero());  // asked for, absent: still known
  top.get("inner").number("x");
  EXPECT_EQ(ErrorOf([&] { top.finish(); }),
            "f.json: line 3: colour: unknown key; did you mean 'color'? known keys here: name, color, inner");
  top.allowKeys({"colour"});
  EXPECT_EQ(ErrorOf([&] { top.finish(); }), "(no error)");
  EXPECT_EQ(ErrorOf([&] { top.get("inner").finish("see the manual"); }),
            "f.json: line 4: inner.y: unknown key; known keys here: x (see the manual)");
  // members() reads them all
  const JsonValue o = Root("{\"a\": 1, \"b\": 2}");
  EXPECT_EQ(o.members().size(), 2u);
  EXPECT_EQ(o.members()[1].key(), "b");
  EXPECT_EQ(ErrorOf([&] { o.finish(); }), "(no error)");
}

// A misspelt key names the nearest known one (edit distance: a swap, a
// missing or extra letter, a change of case); a key far from every known one
// gets the list alone.
TEST(JsonReader, UnknownKeyNamesTheNearestKnownKey) {
  const JsonValue top = Root("{\n \"distnce\": 1,\n \"tua\": 2,\n \"Fov_deg\": 3,\n \"zzz\": 4\n}");
  top.number("distance", 0);
  top.number("tau", 0);
  top.number("fov_deg", 0);
  top.number("zzz", 0);
  EXPECT_EQ(ErrorOf([&] { top.finish("see the manual"); }),
            "f.json: line 2: distnce: unknown key; did you mean 'distance'? known keys here: distance, tau, fov_deg, "
            "zzz (see the manual)");
  top.allowKeys({"distnce"});
  EXPECT_EQ(ErrorOf([&] { top.finish(); }),
            "f.json: line 3: tua: unknown key; did you mean 'tau'? known keys here: distance, tau, fov_deg, zzz, distnce");
  top.allowKeys({"tua"});
  EXPECT_THAT(ErrorOf([&] { top.finish(); }), HasSubstr("line 4: Fov_deg: unknown key; did you mean 'fov_deg'?"));
  const JsonValue far = Root("{\"colour_map\": 1}");
  far.number("size", 0);
  EXPECT_EQ(ErrorOf([&] { far.finish(); }), "f.json: line 1: colour_map: unknown key; known keys here: size");
  EXPECT_EQ(DidYouMean("K", {"D", "alpha"}), "");  // one letter is not a misspelling of another
  EXPECT_EQ(DidYouMean("k", {"D", "K"}), "did you mean 'K'?");
  EXPECT_EQ(NearestName("right_j7", {"right_j0", "right_j6", "head_pan"}), "right_j0");
  EXPECT_EQ(NearestName("tool_clth", {"tool_cloth", "tool_pad"}), "tool_cloth");
}

// finishAll: one call checks every object of a file, however deep, and leaves
// the free-form ones alone.
TEST(JsonReader, FinishAllChecksEveryNestedObject) {
  const JsonValue top = Root("{\"a\": {\"b\": [{\"c\": 1}, {\"c\": 2, \"cc\": 3}]},\n \"free\": {\"x\": {\"y\": 1}},\n"
                             " \"list\": [[{\"deep\": true}]]}");
  for (const JsonValue& e : top.get("a").get("b").elements()) e.number("c");
  top.get("free").allowAnyKeys();
  const JsonValue inner = top.get("list")[0][0];
  EXPECT_EQ(ErrorOf([&] { top.finish(); }), "(no error)");  // the top object alone is fine
  EXPECT_EQ(ErrorOf([&] { top.finishAll(); }),
            "f.json: line 1: a.b[1].cc: unknown key; known keys here: c");  // 2 letters: too short to guess
  top.get("a").get("b")[1].allowKeys({"cc"});
  EXPECT_EQ(ErrorOf([&] { top.finishAll(); }), "f.json: line 3: list[0][0].deep: unknown key; no keys are read here; remove it");
  inner.boolean("deep");
  EXPECT_EQ(ErrorOf([&] { top.finishAll(); }), "(no error)");
}

TEST(JsonReader, VersionCheckNewerMissingAndOtherFormats) {
  const auto check = [](const std::string& text, FormatKey key = FormatKey::kRequired) {
    return ErrorOf([&] { CheckFormatVersion(JsonDocument::Parse(text, "f.json"), "teachbench-dmp", 1, key); });
  };
  EXPECT_EQ(check("{\"format\": \"teachbench-dmp\",\n \"version\": 3}"),
            "f.json: line 2: version: this file is version 3, newer than this teachbench reads (1); update "
            "teachbench or save the file from the newer version in the older format");
  EXPECT_EQ(check("{\"format\": \"teachbench-dmp\"}"), "f.json: line 1: version: missing; add \"version\": 1");
  EXPECT_EQ(check("{\"format\": \"teachbench-scene\", \"version\": 1}"),
            "f.json: line 1: format: expected \"teachbench-dmp\", got \"teachbench-scene\"; this is not a teachbench "
            "dmp file");
  EXPECT_EQ(check("{\"version\": 1}"),
            "f.json: line 1: format: missing; this is not a teachbench dmp file (those start with {\"format\": "
            "\"teachbench-dmp\", \"version\": 1, ...})");
  EXPECT_EQ(check("{\"version\": 1}", FormatKey::kOptional), "(no error)");
  EXPECT_EQ(check("{\"format\": \"teachbench-dmp\", \"version\": \"1\"}"),
            "f.json: line 1: version: expected a whole number, got string \"1\"");
  EXPECT_EQ(check("{\"format\": \"teachbench-dmp\", \"version\": 1.5}"),
            "f.json: line 1: version: expected a whole number, got number 1.5");
  EXPECT_EQ(check("{\"format\": \"teachbench-dmp\", \"version\": 0}"), "f.json: line 1: version: must be 1 or more, got 0");
  EXPECT_EQ(check("[1, 2]"),
            "f.json: line 1: expected a JSON object {\"format\": \"teachbench-dmp\", \"version\": 1, ...}, got array [1,2]");
  const JsonDocument ok = JsonDocument::Parse("{\"format\": \"teachbench-dmp\", \"version\": 1, \"x\": 0}", "f.json");
  EXPECT_EQ(CheckFormatVersion(ok, "teachbench-dmp", 2), 1);
  ok.root().number("x");
  EXPECT_EQ(ErrorOf([&] { ok.root().finish(); }), "(no error)");  // format and version count as read
}

TEST(JsonReader, PathsResolveAgainstTheFilesFolder) {
  TempDir tmp;
  std::ofstream(tmp / "data.csv") << "t\n";
  const std::string file = tmp / "s.json";
  const JsonValue top = JsonDocument::Parse("{\"csv\": \"data.csv\", \"gone\": \"../nope.csv\"}", file).root();
  EXPECT_EQ(top.path("csv"), tmp / "data.csv");
  EXPECT_EQ(top.resolve("a/../b.json"), tmp / "b.json");
  EXPECT_EQ(ErrorOf([&] { top.path("gone"); }),
            file + ": line 1: gone: file not found: " +
                std::filesystem::path(tmp.path()).parent_path().string() + "/nope.csv (relative paths start at the folder of s.json)");
}

// A name longer than a file name may be (4096 bytes here) makes the throwing
// std::filesystem queries throw filesystem_error ("File name too long"), which
// escaped the loaders as an internal error (found by fuzz_script, a replay
// script's "csv" of 5000 characters). It is a file that is not there.
TEST(JsonReader, APathLongerThanTheSystemAllowsIsNotFound) {
  const std::string name(5000, 'c');
  const JsonValue top = JsonDocument::Parse("{\"csv\": \"" + name + ".csv\"}", "/tmp/s.json").root();
  EXPECT_THAT(ErrorOf([&] { top.path("csv"); }), StartsWith("/tmp/s.json: line 1: csv: file not found: /tmp/ccc"));
}

TEST(JsonReader, WithMemberKeepsTheLinesOfTheMovedValue) {
  const JsonDocument doc = JsonDocument::Parse("{\"driver\": {\"tau\": 1},\n \"sweep\": {\"driver.tau\": [2,\n -3]}}", "f.json");
  const JsonValue value = doc.root().get("sweep").get("driver.tau")[1];
  const JsonDocument point = doc.withMember({"driver", "tau"}, value);
  EXPECT_EQ(point.root().get("driver").number("tau"), -3.0);
  EXPECT_EQ(point.root().get("driver").get("tau").line(), 3);
  EXPECT_EQ(doc.root().get("driver").number("tau"), 1.0);  // the original is unchanged
  EXPECT_EQ(doc.withMember({"driver", "k"}, value).root().get("driver").dump(), "{\"k\":-3,\"tau\":1}");
  EXPECT_THROW(doc.withMember({"nothing", "tau"}, value), std::invalid_argument);
}

TEST(JsonReader, DumpWritesKeysSortedAndNumbersAsNlohmannDoes) {
  EXPECT_EQ(Root("{\"b\": 1.50, \"a\": [true, null, \"x\"], \"c\": 2}").dump(), "{\"a\":[true,null,\"x\"],\"b\":1.5,\"c\":2}");
  EXPECT_EQ(Root("{\"s\": \"abc\"}").get("s").shown(), "string \"abc\"");
}

TEST(JsonReader, DeepNestingIsAnErrorNotACrash) {
  EXPECT_THAT(ParseError(std::string(100000, '[')), HasSubstr("nested deeper than 512 levels"));
  EXPECT_EQ(Root(std::string(500, '[') + std::string(500, ']')).size(), 1u);
}

TEST(JsonReader, TextsWithoutLinesNameTheKeyOnly) {
  JsonParseOptions o;
  o.lines = false;
  const JsonValue q = JsonDocument::Parse("{\"j0\": \"fast\"}", "--q", o).root();
  EXPECT_EQ(ErrorOf([&] { q.number("j0"); }), "--q: j0: expected a number, got string \"fast\"");
  EXPECT_THAT(ErrorOf([&] { JsonDocument::Parse("{\"j0\": }", "--q", o); }), StartsWith("--q: column 8: invalid JSON"));
}

TEST(JsonReader, GarbageOnlyEverGivesOneLineUserErrors) {
  // every prefix of a valid file, and a few byte flips: a UserError or a document
  const std::string good = kNested;
  for (size_t n = 0; n < good.size(); ++n) {
    try {
      JsonDocument::Parse(good.substr(0, n), "f.json");
    } catch (const UserError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
  for (size_t i = 0; i < good.size(); ++i) {
    for (char c : {'\0', '\x01', '"', '\\', '\xff', '{', ']', '-', 'e'}) {
      std::string bad = good;
      bad[i] = c;
      try {
        JsonDocument::Parse(bad, "f.json");
      } catch (const UserError& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace tb
