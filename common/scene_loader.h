// Loads a scene file (protobuf text format), applies --set overrides and
// validates it. Every error is a BadInput whose message names the file, the
// line and the field, so users can fix their scene without guessing.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bad_input.h"
#include "scene.pb.h"

namespace google::protobuf {
class EnumDescriptor;
class TextFormat;
}  // namespace google::protobuf

namespace cosim {

struct LoadedScene {
  scene::Scene scene;
  std::string path;       // as given
  std::string directory;  // where relative paths in the scene resolve
  // Where each field was set in the file: "path:line" or just "path" when
  // the field was not written (a default, or set with --set).
  std::string locate(const std::string& field_path) const;

  struct Locations;
  std::shared_ptr<const Locations> locations;
  std::vector<std::string> overrides;  // as applied, "path=value"
};

// What the stability guard's refusals do. kWarn is for mapping where the
// methods fail (`--allow-unstable`): the refusals become warnings and the
// run goes ahead, stopped by the runtime detector if it blows up.
enum class GuardPolicy { kRefuse, kWarn };

// Parses, applies overrides ("field.path=value"), validates and runs the
// stability guard. Warnings go to `warnings`. Throws BadInput.
LoadedScene load_scene(const std::string& path, const std::vector<std::string>& overrides,
                       std::vector<std::string>* warnings = nullptr,
                       GuardPolicy policy = GuardPolicy::kRefuse);

// Parses and applies overrides only (no validation); for tools and tests.
LoadedScene parse_scene(const std::string& path, const std::vector<std::string>& overrides);
LoadedScene parse_scene_text(const std::string& text, const std::string& name,
                             const std::vector<std::string>& overrides = {});

// Sets one scalar field by dotted path, e.g. "fluid.resolution.mach=0.05" or
// "outputs.probes[1].x=0.2". Enum values by name. Throws BadInput.
void apply_override(scene::Scene& scene, const std::string& assignment);

// The values a user may give an enum field, "A, B, C" (the zero value, each
// enum's UNSPECIFIED, left out): for messages that say what is allowed.
std::string allowed_enum_names(const google::protobuf::EnumDescriptor* type);

// The scene in canonical text format, for run folders and digests.
std::string scene_to_text(const scene::Scene& scene);

}  // namespace cosim
