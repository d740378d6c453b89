#include "reproduce_command.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include <gtest/gtest.h>

namespace levyswarm::experiment {
namespace {

using Json = nlohmann::ordered_json;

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
           {{{"a", "levy+apf"}, {"b", "fixed"}, {"test", "paired-rmst-permutation"}, {"p", 0.0123},
             {"p_holm", 0.0246}, {"pairs", 3}, {"a_lower_in", 2}, {"rmst_difference_s", -12.4},
             {"rmst_difference_ci_s", {-30.2, 4.6}}, {"ci_widened", false},
             {"equivalence", {{"margin_s", 13.5}, {"tested", true}, {"p", 0.2}, {"p_holm", 0.4}}},
             {"verdict", "L+P faster (Holm p = 0.025)"}}}}};
}

TEST(Reproduce, SwarmTablesShowTheVaryingFactorsKmRmstAndTheVerdicts) {
  Json trend = {{"strategy", "levy+apf"}, {"a", "a"}, {"b", "b"}, {"test", "paired-rmst-permutation"},
                {"p", 0.5}, {"p_holm", 1.0}, {"rmst_difference_s", 3.0},
                {"rmst_difference_ci_s", {-1.0, 1.0}}, {"ci_widened", true},
                {"equivalence", {{"tested", false}, {"p", 1.0}}}, {"verdict", "inconclusive"}};
  Json family = {{"name", "strategies"}, {"members", 2}, {"alpha", 0.05}, {"equivalence_margin", 0.15}};
  Json trends_family = family;
  trends_family["name"] = "trends";
  const Json summary = {{"kind", "swarm"},
                        {"experiment", "field"},
                        {"x", "controller.potential_field.k_rep"},
                        {"strategies", {"levy+apf", "fixed"}},
                        {"families", {family, trends_family}},
                        {"conditions", {condition("a", 0.5, 30, 40), condition("b", 2, 20, 40)}},
                        {"trends", {trend}}};
  const std::string md = generated_block(summary, "_stamp_");
  EXPECT_NE(md.find("_stamp_"), std::string::npos);
  EXPECT_NE(md.find("| controller.potential_field.k_rep | strategy |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| robots |"), std::string::npos) << "robots do not vary: no column";
  EXPECT_NE(md.find("| 0.5 | L+P | 2/3 | 30 [10, n.r.] | 90 [50, 130] | 100 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2 | FL | 3/3 | 40 [10, n.r.] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.5 | L+P vs FL | 2/3 | -12 [-30, 5] | 0.012 | 0.025 | 14 | 0.40 | L+P faster (Holm p = 0.025) |"),
            std::string::npos) << md;
  EXPECT_NE(md.find("_Family: the 2 comparisons of this table, Holm at alpha = 0.05; equivalence margin 15% of "
                    "B's RMST, tested on paired comparisons (`analysis:` of config/experiments/field.yaml)._"),
            std::string::npos) << md;
  EXPECT_NE(md.find("| L+P | 0.5 | 2 | paired | 3 [-1, 1]^ | 0.50 | 1.00 | inconclusive |"), std::string::npos) << md;
}

TEST(Reproduce, RateTablesShowFindsPerHourAndNoCensoring) {
  const Json group = {{"n", 20}, {"censored", 0}, {"mean", 69.6}, {"ci95_low", 65.2}, {"ci95_high", 74.0},
                      {"median", 69.0}, {"sd", 9.5}};
  Json test = {{"a", "levy"}, {"b", "crw"}, {"test", "paired-mean-permutation"}, {"pairs", 20}, {"a_higher_in", 0},
               {"difference", -27.5}, {"difference_ci", {-32.9, -22.1}}, {"p", 2e-6}, {"p_holm", 8e-5},
               {"equivalence", {{"margin", 14.6}, {"tested", true}, {"p", 1.0}, {"p_holm", 1.0}}},
               {"verdict", "CRW finds more (Holm p < 0.001)"}};
  const Json summary = {{"kind", "swarm"}, {"experiment", "revisit"}, {"x", "targets"}, {"measure", "finds_per_hour"},
                        {"strategies", {"levy", "crw"}},
                        {"families", {{{"name", "strategies"}, {"members", 1}, {"alpha", 0.05},
                                       {"equivalence_margin", 0.15}}}},
                        {"conditions", {{{"id", "c"}, {"factors", {{"targets", 8}}},
                                         {"groups", {{"levy", group}, {"crw", group}}}, {"tests", {test}}}}}};
  const std::string md = generated_block(summary, "_stamp_");
  EXPECT_NE(md.find("| targets | strategy | trials | mean finds/h [95% CI] | median finds/h | sd |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 8 | L | 20 | 69.6 [65.2, 74.0] | 69.0 | 9.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 8 | L vs CRW | 0/20 | -27.5 [-32.9, -22.1] | <0.001 | <0.001 | 14.6 | 1.00 | CRW finds more (Holm p < 0.001) |"), std::string::npos) << md;
  EXPECT_NE(md.find("equivalence margin 15% of B's mean"), std::string::npos) << md;
  EXPECT_NE(md.find("**Trials:** 40, each run to its limit."), std::string::npos) << md;
  EXPECT_EQ(md.find("Censored"), std::string::npos) << md;
  EXPECT_EQ(md.find("KM median"), std::string::npos) << md;
}

TEST(Reproduce, ACheckOfTheDocsFindsAChangedCellAndIgnoresTheStamp) {
  const std::string doc = "a\n<!-- reproduce:fig8 -->\n_Generated by x on 2026-12-19_\n\n| 1 | 2 |\n<!-- /reproduce:fig8 -->\n";
  EXPECT_EQ(block_difference(doc, "fig8", "\n_Generated by y on 2026-12-24_\n\n| 1 | 2 |\n"), "");
  const std::string diff = block_difference(doc, "fig8", "\n_Generated by y_\n\n| 1 | 3 |\n");
  EXPECT_NE(diff.find("docs '| 1 | 2 |', fresh '| 1 | 3 |'"), std::string::npos) << diff;
  EXPECT_NE(block_difference(doc, "fig8", "\n_Generated by y_\n\n| 1 | 2 |\n| more |\n"), "") << "a line more";
  EXPECT_NE(block_difference(doc, "fig9", "x"), "") << "no such block";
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
