// JSON text generation for JsonObject.
#include "hywave/io/json.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <stdexcept>

#include "hywave/io/atomic_file.hpp"

namespace hywave::io {
namespace {

void append_quoted(std::string& out, std::string_view s) {
  out += '"';
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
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
        if (c < 0x20) {
          fmt::format_to(std::back_inserter(out), "\\u{:04x}", static_cast<unsigned>(c));
        } else {
          out += ch;
        }
    }
  }
  out += '"';
}

}  // namespace

std::string json_quote(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  append_quoted(out, s);
  return out;
}

bool JsonObject::contains(std::string_view key) const {
  for (const Member& m : members_) {
    if (m.key == key) return true;
  }
  return false;
}

JsonObject::Member& JsonObject::append(std::string_view key) {
  if (contains(key)) {
    throw std::invalid_argument(fmt::format("JSON object already has the key {}", json_quote(key)));
  }
  Member& m = members_.emplace_back();
  m.key = key;
  return m;
}

JsonObject& JsonObject::add(std::string_view key, double value) {
  Member& m = append(key);
  m.type = std::isfinite(value) ? Type::Number : Type::Null;
  m.number = value;
  return *this;
}

JsonObject& JsonObject::add(std::string_view key, std::int64_t value) {
  Member& m = append(key);
  m.type = Type::Integer;
  m.integer = value;
  return *this;
}

JsonObject& JsonObject::add_unsigned(std::string_view key, std::uint64_t value) {
  Member& m = append(key);
  m.type = Type::Unsigned;
  m.unsigned_integer = value;
  return *this;
}

JsonObject& JsonObject::add(std::string_view key, std::string_view value) {
  Member& m = append(key);
  m.type = Type::String;
  m.text = value;
  return *this;
}

JsonObject& JsonObject::add(std::string_view key, bool value) {
  Member& m = append(key);
  m.type = Type::Bool;
  m.boolean = value;
  return *this;
}

JsonObject& JsonObject::add(std::string_view key, const std::vector<std::string>& values) {
  Member& m = append(key);
  m.type = Type::Strings;
  m.strings = values;
  return *this;
}

JsonObject& JsonObject::add(std::string_view key, JsonObject value) {
  Member& m = append(key);
  m.type = Type::Object;
  m.object.push_back(std::move(value));
  return *this;
}

void JsonObject::write(std::string& out, int indent, int depth) const {
  if (members_.empty()) {
    out += "{}";
    return;
  }
  const bool pretty = indent > 0;
  auto it = std::back_inserter(out);
  out += '{';
  bool first = true;
  for (const Member& m : members_) {
    if (!first) out += ',';
    first = false;
    if (pretty) {
      out += '\n';
      out.append(static_cast<std::size_t>(indent * (depth + 1)), ' ');
    }
    append_quoted(out, m.key);
    out += pretty ? ": " : ":";
    switch (m.type) {
      case Type::Null:
        out += "null";
        break;
      case Type::Number:
        fmt::format_to(it, "{}", m.number);
        break;
      case Type::Integer:
        fmt::format_to(it, "{}", m.integer);
        break;
      case Type::Unsigned:
        fmt::format_to(it, "{}", m.unsigned_integer);
        break;
      case Type::String:
        append_quoted(out, m.text);
        break;
      case Type::Bool:
        out += m.boolean ? "true" : "false";
        break;
      case Type::Object:
        m.object.front().write(out, indent, depth + 1);
        break;
      case Type::Strings:  // one element per line when pretty
        out += '[';
        for (std::size_t k = 0; k < m.strings.size(); ++k) {
          if (k) out += ',';
          if (pretty) {
            out += '\n';
            out.append(static_cast<std::size_t>(indent * (depth + 2)), ' ');
          }
          append_quoted(out, m.strings[k]);
        }
        if (pretty && !m.strings.empty()) {
          out += '\n';
          out.append(static_cast<std::size_t>(indent * (depth + 1)), ' ');
        }
        out += ']';
        break;
    }
  }
  if (pretty) {
    out += '\n';
    out.append(static_cast<std::size_t>(indent * depth), ' ');
  }
  out += '}';
}

std::string JsonObject::str(int indent) const {
  std::string out;
  write(out, indent, 0);
  return out;
}

void write_json_file(const std::filesystem::path& p, const JsonObject& obj, int indent) {
  std::string text = obj.str(indent);
  text += '\n';
  write_file_atomic(p, text);
}

}  // namespace hywave::io
