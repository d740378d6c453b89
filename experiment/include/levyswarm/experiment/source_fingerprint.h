#pragma once
// The fingerprint of the code compiled into this binary, taken at build time
// (experiment/cmake/source_fingerprint.cmake): every trial record carries it, and a resume
// refuses trials made by other code (docs/experiments.md, "Provenance").

#include <string>
#include <utility>
#include <vector>

namespace levyswarm::experiment {

struct CodeFingerprint {
  /// 12 hex digits of the SHA-1 of the source paths' git tree hashes at HEAD (+ the diff and the
  /// untracked files when dirty, then "+dirty" follows); "unknown" when built without git
  /// (a tarball), which matches no recorded fingerprint but "unknown".
  std::string fingerprint;
  std::string commit;   ///< HEAD at build time, 12 hex digits; "unknown" without git
  bool dirty = false;   ///< the paths differed from HEAD at build time
  std::string build;    ///< compiler and build type, e.g. "GNU 12.2.0 Release"
  /// (path, git tree or blob hash at HEAD) of every fingerprinted path: survives a rebase.
  std::vector<std::pair<std::string, std::string>> trees;
};

/// This binary's fingerprint.
const CodeFingerprint& code_fingerprint();

}  // namespace levyswarm::experiment
