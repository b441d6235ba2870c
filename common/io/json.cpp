#include "io/json.h"

#include <cmath>

#include "io/atomic_file.h"
#include "io/number_format.h"

namespace cosim::io {

struct JsonObject::Entry {
  enum class Kind { kNull, kBool, kInteger, kNumber, kString, kObject, kNumbers, kStrings };
  std::string key;
  Kind kind = Kind::kNull;
  bool boolean = false;
  int64_t integer = 0;
  double number = 0;
  std::string text;
  std::unique_ptr<JsonObject> object;
  std::vector<double> numbers;
  std::vector<std::string> strings;

  Entry() = default;
  Entry(const Entry& other)
      : key(other.key),
        kind(other.kind),
        boolean(other.boolean),
        integer(other.integer),
        number(other.number),
        text(other.text),
        object(other.object ? std::make_unique<JsonObject>(*other.object) : nullptr),
        numbers(other.numbers),
        strings(other.strings) {}
  Entry& operator=(const Entry& other) {
    if (this != &other) *this = Entry(other);
    return *this;
  }
  Entry(Entry&&) noexcept = default;
  Entry& operator=(Entry&&) noexcept = default;

  void reset(Kind new_kind) {
    kind = new_kind;
    text.clear();
    object.reset();
    numbers.clear();
    strings.clear();
  }
};

JsonObject::JsonObject() = default;
JsonObject::~JsonObject() = default;
JsonObject::JsonObject(const JsonObject& other) = default;
JsonObject& JsonObject::operator=(const JsonObject& other) = default;
JsonObject::JsonObject(JsonObject&&) noexcept = default;
JsonObject& JsonObject::operator=(JsonObject&&) noexcept = default;

std::string json_quote(std::string_view s) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  for (const char c : s) {
    const auto byte = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (byte < 0x20) {
          out += "\\u00";
          out += kHex[byte >> 4];
          out += kHex[byte & 0xF];
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

JsonObject::Entry& JsonObject::entry_for(std::string_view key) {
  for (auto& entry : entries_)
    if (entry.key == key) return entry;
  entries_.emplace_back();
  entries_.back().key = std::string(key);
  return entries_.back();
}

JsonObject& JsonObject::set(std::string_view key, double value) {
  auto& entry = entry_for(key);
  entry.reset(Entry::Kind::kNumber);
  entry.number = value;
  return *this;
}

JsonObject& JsonObject::set_integer(std::string_view key, int64_t value) {
  auto& entry = entry_for(key);
  entry.reset(Entry::Kind::kInteger);
  entry.integer = value;
  return *this;
}

JsonObject& JsonObject::set(std::string_view key, bool value) {
  auto& entry = entry_for(key);
  entry.reset(Entry::Kind::kBool);
  entry.boolean = value;
  return *this;
}

JsonObject& JsonObject::set(std::string_view key, std::string_view value) {
  auto& entry = entry_for(key);
  entry.reset(Entry::Kind::kString);
  entry.text = std::string(value);
  return *this;
}

JsonObject& JsonObject::set(std::string_view key, const JsonObject& value) {
  // Copy first: value may live inside this object.
  auto copy = std::make_unique<JsonObject>(value);
  auto& entry = entry_for(key);
  entry.reset(Entry::Kind::kObject);
  entry.object = std::move(copy);
  return *this;
}

JsonObject& JsonObject::set_null(std::string_view key) {
  entry_for(key).reset(Entry::Kind::kNull);
  return *this;
}

JsonObject& JsonObject::set_numbers(std::string_view key, std::span<const double> values) {
  std::vector<double> copy(values.begin(), values.end());
  auto& entry = entry_for(key);
  entry.reset(Entry::Kind::kNumbers);
  entry.numbers = std::move(copy);
  return *this;
}

JsonObject& JsonObject::set_strings(std::string_view key, std::span<const std::string> values) {
  std::vector<std::string> copy(values.begin(), values.end());
  auto& entry = entry_for(key);
  entry.reset(Entry::Kind::kStrings);
  entry.strings = std::move(copy);
  return *this;
}

JsonObject& JsonObject::object(std::string_view key) {
  auto& entry = entry_for(key);
  if (entry.kind != Entry::Kind::kObject) {
    entry.reset(Entry::Kind::kObject);
    entry.object = std::make_unique<JsonObject>();
  }
  return *entry.object;
}

bool JsonObject::contains(std::string_view key) const {
  for (const auto& entry : entries_)
    if (entry.key == key) return true;
  return false;
}

size_t JsonObject::size() const {
  return entries_.size();
}

namespace {

void append_json_number(std::string& out, double value) {
  if (std::isfinite(value))
    append_number(out, value);
  else
    out += "null";
}

void newline(std::string& out, int indent, int depth) {
  if (indent <= 0) return;
  out += '\n';
  out.append(static_cast<size_t>(indent) * static_cast<size_t>(depth), ' ');
}

}  // namespace

void JsonObject::dump_to(std::string& out, int indent, int depth) const {
  if (entries_.empty()) {
    out += "{}";
    return;
  }
  const char* separator = indent > 0 ? ": " : ":";
  out += '{';
  for (size_t i = 0; i < entries_.size(); ++i) {
    const auto& entry = entries_[i];
    if (i) out += ',';
    newline(out, indent, depth + 1);
    out += json_quote(entry.key);
    out += separator;
    switch (entry.kind) {
      case Entry::Kind::kNull:
        out += "null";
        break;
      case Entry::Kind::kBool:
        out += entry.boolean ? "true" : "false";
        break;
      case Entry::Kind::kInteger:
        append_number(out, entry.integer);
        break;
      case Entry::Kind::kNumber:
        append_json_number(out, entry.number);
        break;
      case Entry::Kind::kString:
        out += json_quote(entry.text);
        break;
      case Entry::Kind::kObject:
        entry.object->dump_to(out, indent, depth + 1);
        break;
      case Entry::Kind::kNumbers:
        // Arrays stay on one line: they are data, not structure.
        out += '[';
        for (size_t k = 0; k < entry.numbers.size(); ++k) {
          if (k) out += indent > 0 ? ", " : ",";
          append_json_number(out, entry.numbers[k]);
        }
        out += ']';
        break;
      case Entry::Kind::kStrings:
        out += '[';
        for (size_t k = 0; k < entry.strings.size(); ++k) {
          if (k) out += indent > 0 ? ", " : ",";
          out += json_quote(entry.strings[k]);
        }
        out += ']';
        break;
    }
  }
  newline(out, indent, depth);
  out += '}';
}

std::string JsonObject::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  if (indent > 0) out += '\n';
  return out;
}

bool JsonObject::write(const std::string& path, std::string* error) const {
  return write_file_atomic(path, dump(), error);
}

}  // namespace cosim::io
