// Semantic checks of a parsed scene: geometry, physical ranges, references
// between fields. Syntax is the parser's job; stability is the guard's.
#pragma once

#include "scene_loader.h"

namespace cosim {

// Throws BadInput listing every problem as "file:line: field.path: reason".
void validate_scene(const LoadedScene& loaded);

// The grain file path of a scene, resolved against the scene's folder.
std::string resolve_scene_path(const LoadedScene& loaded, const std::string& relative);

}  // namespace cosim
