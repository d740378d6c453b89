#include "picture.h"

#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <stdexcept>

#ifndef LEVYSWARM_SCRIPTS_DIR
#define LEVYSWARM_SCRIPTS_DIR "deploy/scripts"
#endif

namespace levyswarm::cli {

std::filesystem::path scene_file_for(const std::string& picture_file) {
  return std::filesystem::temp_directory_path() /
         ("levyswarm-scene-" + std::to_string(::getpid()) + "-" +
          std::to_string(std::hash<std::string>{}(picture_file) % 100000) + ".json");
}

void draw_picture(const std::filesystem::path& scene_file, const std::string& picture_file) {
  const char* dir = std::getenv("LEVYSWARM_SCRIPTS_DIR");
  const std::string script = std::string(dir ? dir : LEVYSWARM_SCRIPTS_DIR) + "/draw_run.py";
  if (!std::filesystem::exists(scene_file))
    throw std::runtime_error("no scene to draw " + picture_file + " from (" + scene_file.string() + ")");
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + scene_file.string() + "' '" + picture_file + "'";
  const int rc = std::system(cmd.c_str());
  std::filesystem::remove(scene_file);
  if (rc != 0) throw std::runtime_error("drawing " + picture_file + " failed (" + script + ")");
}

}  // namespace levyswarm::cli
