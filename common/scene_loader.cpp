#include "scene_loader.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bounded_file.h"
#include "input_limits.h"
#include "scene_validation.h"
#include "stability_guard.h"

namespace cosim {

namespace pb = google::protobuf;

struct LoadedScene::Locations {
  std::unique_ptr<pb::TextFormat::ParseInfoTree> tree =
      std::make_unique<pb::TextFormat::ParseInfoTree>();
};

namespace {

// One step of a field path: a name, and an index for repeated fields.
struct PathSegment {
  std::string name;
  int index = -1;
};

std::vector<PathSegment> split_field_path(const std::string& path, const std::string& context) {
  std::vector<PathSegment> segments;
  std::stringstream in(path);
  std::string part;
  while (std::getline(in, part, '.')) {
    PathSegment seg;
    const auto open = part.find('[');
    if (open != std::string::npos) {
      const auto close = part.find(']', open);
      if (close == std::string::npos || close + 1 != part.size()) {
        throw BadInput(context + ": malformed index in '" + part + "'");
      }
      const std::string digits = part.substr(open + 1, close - open - 1);
      char* end = nullptr;
      errno = 0;
      const long index = std::strtol(digits.c_str(), &end, 10);
      if (digits.empty() || *end != '\0' || index < 0 || errno == ERANGE) {
        throw BadInput(context + ": index must be a non-negative integer in '" + part + "'");
      }
      if (index > limits::kRepeatedEntries) {
        throw BadInput(context + ": index " + digits + " out of range in '" + part +
                       "' (a list holds at most " + std::to_string(limits::kRepeatedEntries) +
                       " entries)");
      }
      seg.index = static_cast<int>(index);
      part = part.substr(0, open);
    }
    if (part.empty()) throw BadInput(context + ": empty field name in path '" + path + "'");
    seg.name = part;
    segments.push_back(seg);
  }
  if (segments.empty()) throw BadInput(context + ": empty field path");
  return segments;
}

std::string known_fields(const pb::Descriptor* type) {
  std::string names;
  for (int i = 0; i < type->field_count(); ++i) {
    if (!names.empty()) names += ", ";
    names += type->field(i)->name();
  }
  return names;
}

class CollectingErrors : public pb::io::ErrorCollector {
 public:
  CollectingErrors(std::string file, const std::string& text)
      : file_(std::move(file)), text_(text) {}
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (!first_.empty()) return;  // the first error is the one that explains the rest
    first_ = file_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) +
             ": syntax error: " + message;
    // Quote the line itself: parser messages do not always name the field.
    const std::string source = source_line(line);
    if (!source.empty()) first_ += "\n  " + source;
  }
  void AddWarning(int, pb::io::ColumnNumber, const std::string&) override {}
  const std::string& first() const { return first_; }

 private:
  std::string source_line(int line) const {
    std::stringstream in(text_);
    std::string content;
    for (int i = 0; i <= line && std::getline(in, content); ++i) {
    }
    const auto start = content.find_first_not_of(" \t");
    return start == std::string::npos ? "" : content.substr(start);
  }
  std::string file_;
  const std::string& text_;
  std::string first_;
};

LoadedScene parse_text(const std::string& text, const std::string& name,
                       const std::vector<std::string>& overrides) {
  LoadedScene loaded;
  loaded.path = name;
  loaded.directory = std::filesystem::path(name).parent_path().string();
  if (loaded.directory.empty()) loaded.directory = ".";
  auto locations = std::make_shared<LoadedScene::Locations>();

  CollectingErrors errors(name, text);
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(locations->tree.get());
  if (!parser.ParseFromString(text, &loaded.scene)) {
    throw BadInput(errors.first().empty() ? name + ": cannot parse scene" : errors.first());
  }
  loaded.locations = std::move(locations);
  for (const auto& assignment : overrides) {
    apply_override(loaded.scene, assignment);
    loaded.overrides.push_back(assignment);
  }
  return loaded;
}

}  // namespace

std::string LoadedScene::locate(const std::string& field_path) const {
  if (!locations) return path;
  std::vector<PathSegment> segments;
  try {
    segments = split_field_path(field_path, path);
  } catch (const BadInput&) {
    return path;
  }
  const pb::Descriptor* type = scene.GetDescriptor();
  const pb::TextFormat::ParseInfoTree* tree = locations->tree.get();
  int line = -1;
  for (const auto& seg : segments) {
    if (type == nullptr || tree == nullptr) break;
    const pb::FieldDescriptor* field = type->FindFieldByName(seg.name);
    if (field == nullptr) break;
    const int index = field->is_repeated() ? std::max(seg.index, 0) : -1;
    const auto location = tree->GetLocation(field, index);
    if (location.line < 0) break;
    line = location.line;
    if (field->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) break;
    tree = tree->GetTreeForNested(field, index);
    type = field->message_type();
  }
  if (line < 0) return path;
  return path + ":" + std::to_string(line + 1);
}

void apply_override(scene::Scene& scene, const std::string& assignment) {
  const std::string context = "--set " + assignment;
  const auto equals = assignment.find('=');
  if (equals == std::string::npos) throw BadInput(context + ": expected field.path=value");
  const std::string path = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  const auto segments = split_field_path(path, context);

  pb::Message* message = &scene;
  for (size_t s = 0; s < segments.size(); ++s) {
    const auto& seg = segments[s];
    const pb::Descriptor* type = message->GetDescriptor();
    const pb::Reflection* reflection = message->GetReflection();
    const pb::FieldDescriptor* field = type->FindFieldByName(seg.name);
    if (field == nullptr) {
      throw BadInput(context + ": unknown field '" + seg.name + "' in " + type->name() +
                     " (known: " + known_fields(type) + ")");
    }
    const bool last = s + 1 == segments.size();
    if (field->is_repeated()) {
      const int size = reflection->FieldSize(*message, field);
      if (seg.index < 0) throw BadInput(context + ": '" + seg.name + "' is a list; give an index");
      // One past the end appends an entry, so that a parametric run can add a
      // probe or a water box to a scene; further --set lines then fill it in.
      const bool append =
          seg.index == size && field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE && !last;
      if (append) {
        reflection->AddMessage(message, field);
      } else if (seg.index >= size) {
        throw BadInput(context + ": index " + std::to_string(seg.index) + " out of range for '" +
                       seg.name + "' (" + std::to_string(size) + " entries; index " +
                       std::to_string(size) + " appends one)");
      }
    } else if (seg.index >= 0) {
      throw BadInput(context + ": '" + seg.name + "' is not a list");
    }
    if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (last) throw BadInput(context + ": '" + seg.name + "' is a message, not a value");
      message = field->is_repeated() ? reflection->MutableRepeatedMessage(message, field, seg.index)
                                     : reflection->MutableMessage(message, field);
      continue;
    }
    if (!last) throw BadInput(context + ": '" + seg.name + "' is a value, not a message");
    if (field->is_repeated()) throw BadInput(context + ": lists of values cannot be overridden");

    const char* begin = value.c_str();
    char* end = nullptr;
    errno = 0;
    auto bad_value = [&](const std::string& expected) {
      return BadInput(context + ": '" + value + "' is not " + expected + " (field " + path + ")");
    };
    switch (field->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_DOUBLE:
      case pb::FieldDescriptor::CPPTYPE_FLOAT: {
        const double v = std::strtod(begin, &end);
        if (value.empty() || *end != '\0' || errno != 0) throw bad_value("a number");
        if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_DOUBLE) {
          reflection->SetDouble(message, field, v);
        } else {
          reflection->SetFloat(message, field, static_cast<float>(v));
        }
        break;
      }
      case pb::FieldDescriptor::CPPTYPE_INT32:
      case pb::FieldDescriptor::CPPTYPE_INT64: {
        const long long v = std::strtoll(begin, &end, 10);
        if (value.empty() || *end != '\0' || errno != 0) throw bad_value("an integer");
        if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_INT32) {
          if (v < INT32_MIN || v > INT32_MAX) throw bad_value("a 32-bit integer");
          reflection->SetInt32(message, field, static_cast<int32_t>(v));
        } else {
          reflection->SetInt64(message, field, v);
        }
        break;
      }
      case pb::FieldDescriptor::CPPTYPE_UINT32:
      case pb::FieldDescriptor::CPPTYPE_UINT64: {
        if (!value.empty() && value[0] == '-') throw bad_value("a non-negative integer");
        const unsigned long long v = std::strtoull(begin, &end, 10);
        if (value.empty() || *end != '\0' || errno != 0) throw bad_value("a non-negative integer");
        if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_UINT32) {
          if (v > UINT32_MAX) throw bad_value("a 32-bit integer");
          reflection->SetUInt32(message, field, static_cast<uint32_t>(v));
        } else {
          reflection->SetUInt64(message, field, v);
        }
        break;
      }
      case pb::FieldDescriptor::CPPTYPE_BOOL:
        if (value == "true" || value == "1") {
          reflection->SetBool(message, field, true);
        } else if (value == "false" || value == "0") {
          reflection->SetBool(message, field, false);
        } else {
          throw bad_value("true or false");
        }
        break;
      case pb::FieldDescriptor::CPPTYPE_STRING:
        reflection->SetString(message, field, value);
        break;
      case pb::FieldDescriptor::CPPTYPE_ENUM: {
        const pb::EnumValueDescriptor* v = field->enum_type()->FindValueByName(value);
        if (v == nullptr) {
          throw bad_value("one of " + allowed_enum_names(field->enum_type()));
        }
        reflection->SetEnum(message, field, v);
        break;
      }
      case pb::FieldDescriptor::CPPTYPE_MESSAGE:
        break;  // handled above
    }
  }
}

LoadedScene parse_scene_text(const std::string& text, const std::string& name,
                             const std::vector<std::string>& overrides) {
  return parse_text(text, name, overrides);
}

LoadedScene parse_scene(const std::string& path, const std::vector<std::string>& overrides) {
  require_bounded_regular_file(path, "scene file", limits::kSceneFileBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInput(path + ": cannot read scene file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_text(text.str(), path, overrides);
}

LoadedScene load_scene(const std::string& path, const std::vector<std::string>& overrides,
                       std::vector<std::string>* warnings, GuardPolicy policy) {
  LoadedScene loaded = parse_scene(path, overrides);
  validate_scene(loaded);
  const GuardReport guard = run_stability_guard(loaded);
  if (warnings != nullptr) {
    for (const auto& w : guard.warnings) warnings->push_back(w);
  }
  if (!guard.errors.empty() && policy == GuardPolicy::kWarn) {
    if (warnings != nullptr) {
      for (const auto& e : guard.errors) warnings->push_back("allowed by --allow-unstable: " + e);
    }
  } else if (!guard.errors.empty()) {
    std::string message = "scene refused by the stability guard:";
    for (const auto& e : guard.errors) message += "\n  " + e;
    throw BadInput(message);
  }
  return loaded;
}

std::string allowed_enum_names(const pb::EnumDescriptor* type) {
  std::string names;
  for (int i = 1; i < type->value_count(); ++i) {
    if (!names.empty()) names += ", ";
    names += type->value(i)->name();
  }
  return names;
}

std::string scene_to_text(const scene::Scene& scene) {
  std::string text;
  pb::TextFormat::Printer printer;
  printer.PrintToString(scene, &text);
  return text;
}

}  // namespace cosim
