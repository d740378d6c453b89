#pragma once
// A run's picture, drawn by the front door from the scene a run wrote (sim::RunTrace): the arena,
// obstacles, targets found or not and every path, by deploy/scripts/draw_run.py (matplotlib).

#include <filesystem>
#include <string>

namespace levyswarm::cli {

/// A file for a run's scene next to the picture's process (unique per process and picture).
std::filesystem::path scene_file_for(const std::string& picture_file);

/// Draws picture_file (.png or .svg) from scene_file, then removes scene_file; throws
/// std::runtime_error if it cannot.
void draw_picture(const std::filesystem::path& scene_file, const std::string& picture_file);

}  // namespace levyswarm::cli
