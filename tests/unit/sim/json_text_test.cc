#include "levyswarm/sim/json_text.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace levyswarm::sim {
namespace {

double parsed(const std::string& text) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  EXPECT_EQ(ec, std::errc()) << text;
  EXPECT_EQ(end, text.data() + text.size()) << text;
  return v;
}

uint64_t bits(double v) {
  uint64_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

// Significant digits of a decimal text ("0.0012e+03" -> 2).
int significant_digits(const std::string& text) {
  std::string d;
  for (char c : text) {
    if (c == 'e') break;
    if (c >= '0' && c <= '9') d += c;
  }
  const auto first = d.find_first_not_of('0');
  if (first == std::string::npos) return 0;
  return static_cast<int>(d.find_last_not_of('0') - first + 1);
}

TEST(NumberText, ShortestThatReadsBack) {
  EXPECT_EQ(number_text(0.1 + 0.2), "0.30000000000000004");  // not 0.3: another double
  EXPECT_EQ(number_text(52.352000000000004), "52.352000000000004");
  EXPECT_EQ(number_text(52.352), "52.352");
  EXPECT_EQ(number_text(691 * 0.032), "22.112000000000002");  // a step time: step x dt
  EXPECT_EQ(number_text(1e-300), "1e-300");
  EXPECT_EQ(number_text(5e-324), "5e-324");
  EXPECT_EQ(number_text(5.0), "5");
  EXPECT_EQ(number_text(-2.5), "-2.5");
  EXPECT_EQ(number_text(std::nan("")), "nan");
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(number_text(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(JsonNumber, LaidOutAsNlohmannWritesADouble) {
  EXPECT_EQ(json_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(json_number(52.352), "52.352");
  EXPECT_EQ(json_number(1.0), "1.0") << "an integral double stays a double";
  EXPECT_EQ(json_number(100.0), "100.0");
  EXPECT_EQ(json_number(0.0), "0.0");
  EXPECT_EQ(json_number(-0.0), "-0.0");
  EXPECT_EQ(json_number(1e14), "100000000000000.0");
  EXPECT_EQ(json_number(123456789012345.0), "123456789012345.0");
  EXPECT_EQ(json_number(1e15), "1e+15");
  EXPECT_EQ(json_number(0.0001), "0.0001");
  EXPECT_EQ(json_number(1.5e22), "1.5e+22");
  EXPECT_EQ(json_number(0.001234), "0.001234");
  EXPECT_EQ(json_number(1e-5), "1e-05");
  EXPECT_EQ(json_number(1e-300), "1e-300");
  EXPECT_EQ(json_number(-1.25e-7), "-1.25e-07");
  EXPECT_EQ(json_number(std::nan("")), "null") << "JSON has no NaN";
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  for (double v : {1e14, 1e15, 1.5e22, 0.0001, 1e-5, 91.328, -0.0, 3.0})
    EXPECT_EQ(json_number(v), nlohmann::json(v).dump()) << "where Grisu2 is shortest: the same text";
}

TEST(JsonNumber, ShorterThanNlohmannWhereGrisu2IsNot) {
  // 40964 x 0.1: nlohmann's Grisu2 writes 4096.4000000000005; one digit fewer reads back too.
  const double v = 40964 * 0.1;
  EXPECT_EQ(nlohmann::json(v).dump(), "4096.4000000000005");
  EXPECT_EQ(json_number(v), "4096.400000000001");
  EXPECT_EQ(bits(parsed(json_number(v))), bits(v));
}

TEST(JsonNumber, EveryDoubleReadsBackExactlyWithTheShortestDigits) {
  std::mt19937_64 rng(19);
  for (int i = 0; i < 200000; ++i) {
    uint64_t u = rng();
    double v = 0;
    std::memcpy(&v, &u, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string text = json_number(v);
    ASSERT_EQ(bits(parsed(text)), bits(v)) << text;
    ASSERT_EQ(nlohmann::json::parse(text).get<double>(), v) << text;
    char sci[64];
    const auto r = std::to_chars(sci, sci + sizeof sci, v, std::chars_format::scientific);
    ASSERT_EQ(significant_digits(text), significant_digits(std::string(sci, r.ptr))) << text;
    ASSERT_LE(significant_digits(text), significant_digits(nlohmann::json(v).dump())) << text;
  }
}

TEST(JsonText, TheLayoutOfNlohmannsDump) {
  nlohmann::ordered_json j;
  j["seed"] = 1;
  j["big"] = uint64_t{18446744073709551615u};
  j["negative"] = -3;
  j["name"] = "tab\there \"quoted\" \xc3\xa9";
  j["ok"] = true;
  j["none"] = nullptr;
  j["time_s"] = 91.328;
  j["whole_s"] = 2.0;
  j["empty_list"] = nlohmann::ordered_json::array();
  j["empty_map"] = nlohmann::ordered_json::object();
  j["finds"] = {{{"id", 0}, {"found_at_s", 0.5}}, {{"id", 1}, {"found_at_s", 1e-5}}};
  j["nested"] = {{"a", {1, 2.25, "x"}}};
  EXPECT_EQ(json_text(j), j.dump());
  EXPECT_EQ(json_text(j, 2), j.dump(2));
  EXPECT_EQ(json_text(j, 4), j.dump(4));
  const nlohmann::json unordered = nlohmann::json::parse(j.dump());
  EXPECT_EQ(json_text(unordered), unordered.dump());
  EXPECT_EQ(json_text(unordered, 2), unordered.dump(2));
}

TEST(JsonText, FloatsInTheirShortestFormAndNonFiniteAsNull) {
  nlohmann::ordered_json j;
  j["a"] = 40964 * 0.1;
  j["b"] = {std::nan(""), -std::numeric_limits<double>::infinity(), 0.1 + 0.2};
  EXPECT_EQ(json_text(j), R"({"a":4096.400000000001,"b":[null,null,0.30000000000000004]})");
  EXPECT_EQ(json_text(j, 1), "{\n \"a\": 4096.400000000001,\n \"b\": [\n  null,\n  null,\n  "
                             "0.30000000000000004\n ]\n}");
  // What it writes reads back to the same values, and writes the same text again.
  const auto back = nlohmann::ordered_json::parse(json_text(j));
  EXPECT_EQ(back["a"].get<double>(), 40964 * 0.1);
  EXPECT_EQ(json_text(back), json_text(j));
}

// The run line's times: step x dt's float noise is not written, a true difference is.
TEST(TimeAsWritten, DropsTheNoiseOfStepTimesDtOnly) {
  EXPECT_EQ(json_number(time_as_written(1636 * 0.032)), "52.352");
  EXPECT_NE(1636 * 0.032, 52.352);  // the noise this is about
  EXPECT_EQ(json_number(time_as_written(3272 * 0.016)), "52.352");
  double sum = 0;
  for (int i = 0; i < 29536; ++i) sum += 0.016;  // time in a mode: a sum of dt
  EXPECT_EQ(json_number(time_as_written(sum)), "472.576");
  EXPECT_EQ(json_number(time_as_written(74.432)), "74.432");
  EXPECT_EQ(json_number(time_as_written(0.000001)), "1e-06");  // a microsecond step survives
  EXPECT_EQ(json_number(time_as_written(-1.0)), "-1.0");       // "not found"
  EXPECT_EQ(time_as_written(120.0), 120.0);
  EXPECT_TRUE(std::isnan(time_as_written(std::nan(""))));
}

}  // namespace
}  // namespace levyswarm::sim
