// A small JSON writer for run summaries: nested objects of numbers, strings and booleans,
// members kept in insertion order. Strings are escaped per RFC 8259; doubles are printed in the
// shortest form that reads back to the same value, and non-finite doubles as null.
#pragma once
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace hywave::io {

/// Integer types other than bool and std::int64_t, which have their own add() overloads.
template <class T>
concept OtherInteger = std::integral<T> && !std::same_as<T, bool> && !std::same_as<T, std::int64_t>;

class JsonObject {
 public:
  /// Each add() appends a member and returns *this for chaining. Adding a key that is already
  /// present throws std::invalid_argument. Strings are expected to be UTF-8 and are not checked.
  JsonObject& add(std::string_view key, double value);
  JsonObject& add(std::string_view key, std::int64_t value);
  JsonObject& add(std::string_view key, std::string_view value);
  JsonObject& add(std::string_view key, const std::string& value) {
    return add(key, std::string_view(value));
  }
  JsonObject& add(std::string_view key, const char* value) {
    return add(key, std::string_view(value));
  }
  JsonObject& add(std::string_view key, bool value);
  JsonObject& add(std::string_view key, JsonObject value);
  /// An array of strings.
  JsonObject& add(std::string_view key, const std::vector<std::string>& values);
  /// Any other integer type (int, std::size_t, ...); unsigned values above INT64_MAX are exact.
  template <OtherInteger T>
  JsonObject& add(std::string_view key, T value) {
    if constexpr (std::is_signed_v<T>) {
      return add(key, static_cast<std::int64_t>(value));
    } else {
      return add_unsigned(key, static_cast<std::uint64_t>(value));
    }
  }

  bool contains(std::string_view key) const;
  std::size_t size() const { return members_.size(); }
  bool empty() const { return members_.empty(); }

  /// The text. indent > 0: one member per line, nested objects indented by `indent` more
  /// spaces; indent <= 0: compact, on one line. No trailing newline.
  std::string str(int indent = 2) const;

 private:
  enum class Type : std::uint8_t { Null, Number, Integer, Unsigned, String, Bool, Object, Strings };
  struct Member {
    std::string key;
    Type type = Type::Null;
    double number = 0.0;
    std::int64_t integer = 0;
    std::uint64_t unsigned_integer = 0;
    bool boolean = false;
    std::string text;
    std::vector<JsonObject> object;  ///< exactly one element when type == Object
    std::vector<std::string> strings;  ///< type == Strings
  };

  JsonObject& add_unsigned(std::string_view key, std::uint64_t value);
  Member& append(std::string_view key);
  void write(std::string& out, int indent, int depth) const;

  std::vector<Member> members_;
};

/// `s` as a JSON string literal, quotes included.
std::string json_quote(std::string_view s);

/// Write obj.str(indent) and a newline to `p` with write_file_atomic. Throws IoError.
void write_json_file(const std::filesystem::path& p, const JsonObject& obj, int indent = 2);

}  // namespace hywave::io
