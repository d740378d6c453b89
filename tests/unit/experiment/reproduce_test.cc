#include "reproduce_command.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include <gtest/gtest.h>

namespace levyswarm::experiment {
namespace {

using Json = nlohmann::json;

TEST(Reproduce, ReplacesOnlyItsOwnBlockAndKeepsTheMarkers) {
  const std::string doc =
      "intro\n<!-- reproduce:fig8 -->\nold 8\n<!-- /reproduce:fig8 -->\nmiddle\n"
      "<!-- reproduce:fig9 -->\nold 9\n<!-- /reproduce:fig9 -->\nend\n";
  const std::string out = replace_block(doc, "fig8", "\nnew 8\n");
  EXPECT_EQ(out,
            "intro\n<!-- reproduce:fig8 -->\nnew 8\n<!-- /reproduce:fig8 -->\nmiddle\n"
            "<!-- reproduce:fig9 -->\nold 9\n<!-- /reproduce:fig9 -->\nend\n");
  EXPECT_EQ(replace_block(out, "fig8", "\nnew 8\n"), out) << "idempotent";
  EXPECT_THROW(replace_block(doc, "alpha", "x"), std::runtime_error);
}

Json condition(const std::string& id, double k, double median_a, double median_b) {
  Json g_a = {{"n", 3}, {"censored", 1}, {"mean", 100.0}, {"km_median_s", median_a},
              {"km_median_ci_s", {10.0, nullptr}}, {"rmst_s", 90.0}, {"rmst_ci_s", {50.0, 130.0}}};
  Json g_b = g_a;
  g_b["km_median_s"] = median_b;
  g_b["censored"] = 0;
  return {{"id", id},
          {"factors", {{"robots", 10}, {"targets", 8}, {"controller.potential_field.k_rep", k}}},
          {"groups", {{"levy+apf", g_a}, {"fixed", g_b}}},
          {"tests",
           {{{"a", "levy+apf"}, {"b", "fixed"}, {"p", 0.0123}, {"pairs", 3}, {"a_lower_in", 2},
             {"median_difference", -5.0}, {"logrank_p", 0.5}}}}};
}

TEST(Reproduce, SwarmTablesShowTheVaryingFactorsKmRmstAndPower) {
  const Json summary = {{"kind", "swarm"},
                        {"x", "controller.potential_field.k_rep"},
                        {"strategies", {"levy+apf", "fixed"}},
                        {"conditions", {condition("a", 0.5, 30, 40), condition("b", 2, 20, 40)}}};
  // Paired differences 10, 20, 30 s: sd 10 s, so (1.96 + 0.84) 10 / sqrt(3) sqrt(pi / 3) = 16.5.
  Json trials = Json::array();
  for (int seed = 1; seed <= 3; ++seed) {
    trials.push_back({{"condition", "a"}, {"strategy", "levy+apf"}, {"seed", seed}, {"value", 100.0 + 10 * seed}});
    trials.push_back({{"condition", "a"}, {"strategy", "fixed"}, {"seed", seed}, {"value", 100.0}});
  }
  const std::string md = generated_block(summary, trials, "_stamp_");
  EXPECT_NE(md.find("_stamp_"), std::string::npos);
  EXPECT_NE(md.find("| controller.potential_field.k_rep | strategy |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| robots |"), std::string::npos) << "robots do not vary: no column";
  EXPECT_NE(md.find("| 0.5 | L+P | 2/3 | 30 [10, n.r.] | 90 [50, 130] | 100 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2 | FL | 3/3 | 40 [10, n.r.] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.5 | L+P vs FL | 2/3 | -5 | 0.012 | 0.50 | 17 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2 | L+P vs FL | 2/3 | -5 | 0.012 | 0.50 | - |"), std::string::npos)
      << "no trials of condition b: no power figure\n" << md;
}

TEST(Reproduce, EveryItemHasAnExperimentFileAndABlockInTheDocs) {
  const std::filesystem::path source = LEVYSWARM_SOURCE_DIR;
  std::ifstream in(source / "docs" / "experiments.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::set<std::string> names;
  for (const auto& item : reproduce_items()) {
    EXPECT_TRUE(names.insert(item.name).second) << item.name;
    EXPECT_TRUE(std::filesystem::exists(source / "config" / "experiments" / (item.name + ".yaml")))
        << item.name;
    EXPECT_NO_THROW(replace_block(doc, item.name, "x")) << item.name;
  }
}

}  // namespace
}  // namespace levyswarm::experiment
