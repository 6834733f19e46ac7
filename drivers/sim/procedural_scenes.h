#pragma once
// Generator of the built-in scenes under resources/scenes/. The committed files are its
// output (`parallax make-scenes --out resources/scenes`); a test checks they match.

#include <filesystem>
#include <string>
#include <vector>

namespace parallax::sim {

std::vector<std::string> proceduralSceneNames();

/// Writes `<dir>/<name>/scene.yaml` and its mesh files. Throws FileError.
void writeProceduralScene(const std::string& name, const std::filesystem::path& dir);

}  // namespace parallax::sim
