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
  json::Object run{{"name", "a\"b\\c\n\x01θ"},
                   {"seed", std::uint64_t{9223372036854775807ULL}},
                   {"exit_code", nullptr},
                   {"ok", true},
                   {"grid", json::Object{{"spsa.l", "1e-3"}}}};
  const json::Value doc = json::Object{{"runs", json::Array{run, run}}, {"format_version", 1}};
  const std::string text = json::write(doc);
  EXPECT_EQ(json::write(json::parse(text)), text);
  const json::Value back = json::parse(text);
  const json::Object& r = *back.object()->at("runs").array()->at(1).object();
  EXPECT_EQ(*r.at("name").string(), "a\"b\\c\n\x01θ");
  EXPECT_EQ(r.at("seed").number()->text, "9223372036854775807");
  EXPECT_EQ(*json::parse("\"\\u00e9\\ud83d\\ude00\"").string(), "é😀");
}

TEST(ManifestJson, RefusesMalformedText) {
  for (const char* bad : {"", "{", "{\"a\" 1}", "[1,]", "\"open", "{\"a\":1} x", "nul", "[-]"})
    EXPECT_THROW((void)json::parse(bad), std::runtime_error) << bad;
  std::string deep(100, '[');
  EXPECT_THROW((void)json::parse(deep + std::string(100, ']')), std::runtime_error);
}

}  // namespace
}  // namespace spsarl::run
