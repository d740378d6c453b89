#pragma once
// The one way every levyswarm executable parses its command line, so that a bad flag or a
// missing scenario file is one line on stderr and exit code kExitUsage (2) in every process,
// not CLI11's own codes (105 for a missing file, 109 for an unknown flag) and two lines.

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/App.hpp>
#include <CLI/Validators.hpp>

#include "levyswarm/bus/exit_codes.h"

namespace levyswarm::process {

/// A file flag whose name must end in one of extensions (".png", ".svg"): a wrong name is then
/// a parse error (exit 2, one line) before anything has started, not a runtime failure.
inline CLI::Validator file_extension(std::vector<std::string> extensions) {
  std::string names;
  for (const auto& e : extensions) names += (names.empty() ? "" : " or ") + e;
  return CLI::Validator(
      [extensions, names](std::string& file) -> std::string {
        const auto ext = std::filesystem::path(file).extension().string();
        for (const auto& e : extensions)
          if (ext == e) return {};
        return "expected a " + names + " file: " + file;
      },
      "FILE(" + names + ")");
}

/// Parses argv into app. Returns nothing when the program should go on; else the exit code to
/// return: 0 after --help (printed as CLI11 does), kExitUsage after a parse or validation error,
/// printed as "<program> [subcommand]: <what is wrong> (see <program> [subcommand] --help)", one line.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv,
                                             const std::string& program) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --help-all
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n' || c == '\r') c = ' ';
    // "levyswarm run: ...": the subcommand whose flags were wrong, as the user typed it.
    std::string who = program;
    for (const CLI::App* a = &app; !a->get_subcommands().empty();) {
      a = a->get_subcommands().front();
      who += " " + a->get_name();
    }
    std::fprintf(stderr, "%s: %s (see %s --help)\n", who.c_str(), what.c_str(), who.c_str());
    return bus::kExitUsage;
  }
}

}  // namespace levyswarm::process
