#pragma once
// Numbers in the files the project writes (run lines, trial records, manifests, summaries,
// recordings' scenes): every double in the shortest text that reads back to the same double,
// one writer for all of them. nlohmann's dump is close (Grisu2) but now and then one digit
// longer than needed; std::to_chars is the shortest by definition.

#include <string>

#include <nlohmann/json.hpp>

namespace levyswarm::sim {

/// The shortest decimal text that reads back (strtod, from_chars) to exactly v, as
/// std::to_chars gives it: "0.30000000000000004", "52.352", "1e-300", "5"; "nan", "inf",
/// "-inf" for the non-finite.
std::string number_text(double v);

/// A simulated time, in s, as the files give it: to the nanosecond. Simulated times are whole
/// steps of at least a microsecond, so this drops only the floating-point noise of step x dt
/// or of a sum of dt (1636 x 0.032 is 52.352000000000004, a double one unit in the last place
/// away from 52.352). Never used for what the simulation computes: only for what it writes.
double time_as_written(double s);

/// v as a JSON number: number_text's digits laid out as nlohmann writes a double (fixed notation
/// from 0.0001 to below 1e15, else "1.5e+22"; an integral value keeps ".0", so that it
/// reads back as a double). JSON has no NaN or infinity: those are "null", as nlohmann's.
std::string json_number(double v);

/// j as j.dump(indent) writes it (the same layout, escaping, key order and integers), with every
/// floating-point number as json_number writes it. indent < 0: one line.
std::string json_text(const nlohmann::json& j, int indent = -1);
std::string json_text(const nlohmann::ordered_json& j, int indent = -1);

}  // namespace levyswarm::sim
