// --grid parsing, the grid point -> run name encoding, and the manifest's JSON round trip.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "../../src/run/json.hpp"
#include "spsarl/run/sweep.hpp"

namespace spsarl::run {
namespace {

SweepOptions with_grids(std::vector<std::string> grids) {
  SweepOptions o;
  o.configs = {"c.toml"};
  o.out_dir = "out";
  o.grids = std::move(grids);
  return o;
}

TEST(Grid, ParsesAxesInOrderAndKeepsCommasInsideArraysAndStrings) {
  const auto axes = parse_grids(with_grids({"spsa.l = 1e-3, 1e-2", "x.y=[1,2],\"a,b\",3"}));
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_EQ(axes[0].key, "spsa.l");
  EXPECT_EQ(axes[0].values, (std::vector<std::string>{"1e-3", "1e-2"}));
  EXPECT_EQ(axes[1].values, (std::vector<std::string>{"[1,2]", "\"a,b\"", "3"}));
}

TEST(Grid, RefusesMalformedListsAndClashes) {
  const auto refused = [](SweepOptions o, const std::string& part) {
    try {
      (void)parse_grids(o);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << part;
  };
  refused(with_grids({"spsa.l"}), "expected section.key=value1,value2");
  refused(with_grids({"=1,2"}), "expected section.key=value1,value2");
  refused(with_grids({"spsa.l= "}), "no values");
  refused(with_grids({"spsa.l=1,,2"}), "an empty value");
  refused(with_grids({"spsa.l=1,2,1"}), "the value 1 is listed twice");
  refused(with_grids({"spsa.l=1", "spsa.l=2"}), "--grid spsa.l is given twice");
  refused(with_grids({"run.seed=1,2"}), "use --seeds");
  SweepOptions o = with_grids({"spsa.c=0.1,0.2"});
  o.sets = {"spsa.c=0.3"};
  refused(o, "--grid spsa.c=0.1,0.2 and --set spsa.c=0.3 both set spsa.c");
  o = with_grids({"spsa.variant=all,output"});
  o.variants = {"all"};
  refused(o, "--variants both set spsa.variant");
}

TEST(Grid, PlanIsTheProductTimesSeedsWithTheLastAxisFastest) {
  SweepOptions o = with_grids({"spsa.l=1e-3,1e-2", "spsa.c=0.05,0.1,0.2"});
  o.seeds = "0-1";
  o.variants = {"all", "output"};
  const auto runs = plan_sweep(o);
  ASSERT_EQ(runs.size(), 2u * 2 * 3 * 2);
  EXPECT_EQ(runs[0].grid, (GridPoint{{"spsa.l", "1e-3"}, {"spsa.c", "0.05"}}));
  EXPECT_EQ(runs[1].seed, 1u);
  EXPECT_EQ(runs[2].grid, (GridPoint{{"spsa.l", "1e-3"}, {"spsa.c", "0.1"}}));
  EXPECT_EQ(runs[12].variant, "output");
}

TEST(Grid, RefusesATooLargeProductBeforeEnumeratingIt) {
  std::string values = "1";
  for (int i = 2; i <= 1000; ++i) values.append(",").append(std::to_string(i));
  SweepOptions o = with_grids({"spsa.l=" + values, "spsa.c=" + values, "spsa.L=" + values});
  try {
    (void)plan_sweep(o);
    ADD_FAILURE() << "a 10^9-point grid was planned";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("more than the 100000"), std::string::npos) << e.what();
  }
}

TEST(Grid, EncodingIsPortableAndInjective) {
  EXPECT_EQ(encode_grid_item("spsa.l", "1e-3"), "spsa.l_e1e_m3");
  EXPECT_EQ(encode_grid_item("env.max_episode_steps", "200"), "env.max__episode__steps_e200");
  EXPECT_EQ(encode_grid_item("env.observation", "\"full\""), "env.observation_e_x22full_x22");
  EXPECT_EQ(encode_grid_item("spsa.c", "+0.5"), "spsa.c_e_p0.5");
  EXPECT_EQ(grid_tag({{"spsa.l", "1e-3"}, {"spsa.c", "0.1"}}), "spsa.l_e1e_m3-spsa.c_e0.1");
  // Values that differ only where escapes could collide still give distinct names.
  std::set<std::string> names;
  for (const std::string v :
       {"a_e", "a=", "a_", "a__", "a-", "a_m", "a+", "a_p", "a/", "a_x2f", "a b", "a\xcf\x80"}) {
    const std::string e = encode_grid_item("k", v);
    EXPECT_TRUE(names.insert(e).second) << v << " -> " << e;
    EXPECT_EQ(
        e.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._"),
        std::string::npos)
        << e;
  }
}

TEST(ManifestJson, RoundTripsWhatItWrites) {
  const json::Value run{{"name", "a\"b\\c\n\x01\x7f\r\u03b8"},
                        {"seed", std::uint64_t{18446744073709551615ULL}},
                        {"exit_code", nullptr},
                        {"ok", true},
                        {"grid", json::Value{{"spsa.l", "1e-3"}}}};
  const json::Value doc{{"runs", json::Value::array({run, run})}, {"format_version", 1}};
  const std::string text = json::write(doc);
  EXPECT_EQ(json::write(json::parse(text)), text);
  const json::Value back = json::parse(text);
  const json::Value& r = back.at("runs").at(1);
  EXPECT_EQ(r.at("name").get<std::string>(), "a\"b\\c\n\x01\x7f\r\u03b8");
  EXPECT_EQ(r.at("seed").get<std::uint64_t>(), 18446744073709551615ULL);
  EXPECT_EQ(json::parse("\"\\u00e9\\ud83d\\ude00\"").get<std::string>(), "\u00e9\U0001F600");
}

// The bytes every manifest has had: sorted keys, two-space indent, one array element per line with
// its objects inline, only " \\ \\n \\t escaped short and other control bytes as \\u00xx.
TEST(ManifestJson, WritesTheManifestLayout) {
  const json::Value doc{{"b", json::Value::array({json::Value{{"y", "\t\r\b"}, {"x", json::Value::array({1, 2})}},
                                                  json::Value::object()})},
                        {"a", -3},
                        {"c", json::Value::object()},
                        {"d", json::Value::array()}};
  EXPECT_EQ(json::write(doc),
            "{\n"
            "  \"a\": -3,\n"
            "  \"b\": [\n"
            "    {\"x\": [1, 2], \"y\": \"\\t\\u000d\\u0008\"},\n"
            "    {}\n"
            "  ],\n"
            "  \"c\": {\n"
            "  },\n"
            "  \"d\": [\n"
            "  ]\n"
            "}\n");
}

// A file path may be any bytes, JSON text only UTF-8: what is not UTF-8 is written as U+FFFD,
// so the manifest stays readable (its other strings are unchanged).
TEST(ManifestJson, WritesBytesThatAreNotUtf8AsReplacementCharacters) {
  const std::string path = "cfg\xff/a\xc3(\xe2\x82/\xed\xa0\x80\u00e9.toml";
  const std::string read_back = "cfg\uFFFD/a\uFFFD(\uFFFD\uFFFD/\uFFFD\uFFFD\uFFFD\u00e9.toml";
  EXPECT_EQ(json::as_written(path), read_back);
  EXPECT_EQ(json::as_written("plain \u03b8 \U0001F600"), "plain \u03b8 \U0001F600");
  const json::Value back = json::parse(json::write(json::Value{{"config", path}}));
  EXPECT_EQ(back.at("config").get<std::string>(), read_back);
  // Earlier versions wrote such bytes as they were.
  EXPECT_EQ(json::parse("{\"config\": \"" + path + "\"}").at("config").get<std::string>(), read_back);
}

TEST(ManifestJson, RefusesMalformedText) {
  for (const char* bad : {"", "{", "{\"a\" 1}", "[1,]", "\"open", "{\"a\":1} x", "nul", "[-]", "\xff"}) {
    try {
      (void)json::parse(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("malformed JSON at line 1, column ", 0), 0u) << e.what();
      EXPECT_EQ(std::string(e.what()).find("json.exception"), std::string::npos) << e.what();
    }
  }
  std::string deep(100, '[');
  EXPECT_THROW((void)json::parse(deep + std::string(100, ']')), std::runtime_error);
  std::string ok(60, '[');
  EXPECT_NO_THROW((void)json::parse(ok + std::string(60, ']')));
}

}  // namespace
}  // namespace spsarl::run
