// Private to io/: a small reader for one YAML mapping of a case file. Each accessor declares a
// key (so the reader knows every valid key of the mapping), converts and range-checks its value
// and raises InputError with file, line and dotted key path. finish() reports leftover keys,
// suggesting the nearest declared one. A reader in dry-run mode has no data: it only records
// the key paths that are declared, which is how known_case_keys() is generated.
#pragma once
#include <yaml-cpp/yaml.h>

#include <climits>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hywave/geometry/vec2.hpp"

namespace hywave::io_detail {

/// Where values come from: the file label, and the nodes that overrides put into the tree
/// (reported as file "--set", line 0).
class SourceContext {
 public:
  explicit SourceContext(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }
  /// Registers `node` and everything below it as coming from an override.
  void add_override_node(const YAML::Node& node);
  /// Every valid key path ("probes[].x"), to tell a misspelt key from a valid one not yet read.
  void set_known_keys(std::vector<std::string> keys) { known_keys_ = std::move(keys); }
  /// True when `key_path` ("probes[2].x") is a valid key; always true without a key list.
  bool is_known_key(const std::string& key_path) const;
  /// 1-based line of `node`; 0 for override nodes and nodes without a position.
  int line_of(const YAML::Node& node) const;
  /// Throws InputError at `node`'s location.
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key_path,
                         const std::string& message) const;

 private:
  bool from_override(const YAML::Node& node) const;
  std::string file_;
  std::vector<YAML::Node> override_nodes_;
  std::vector<std::string> known_keys_;
};

/// The most points a list of [x, z] pairs may hold (walls, polygons, hulls): the geometry checks
/// and the lattice generation visit every edge per lattice point, and a drawn outline needs far
/// fewer.
constexpr std::size_t kMaxPoints = 10000;

/// A numeric interval: bounds are optional, each inclusive or exclusive.
struct Range {
  std::optional<double> lo, hi;
  bool lo_inclusive = true, hi_inclusive = true;
  bool contains(double v) const;
  std::string describe() const;  ///< e.g. "> 0", ">= 0", "in (0, 1]"
};
Range greater_than(double lo);
Range at_least(double lo);
Range between(double lo, bool lo_inclusive, double hi, bool hi_inclusive);

/// Formats a double with the shortest representation that reads back to the same value.
std::string format_number(double v);

/// Levenshtein distance with adjacent transpositions counted as one edit.
int edit_distance(const std::string& a, const std::string& b);

class MapReader {
 public:
  /// Reads `node` (must be a mapping; null counts as empty) found at `path` ("" for the root).
  MapReader(const SourceContext& ctx, const YAML::Node& node, std::string path);
  /// A dry-run reader: no data, declared key paths are appended to `keys`.
  MapReader(std::vector<std::string>& keys, std::string path);

  bool dry_run() const { return keys_ != nullptr; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }
  int line() const { return ctx_ ? ctx_->line_of(node_) : 0; }
  std::string key_path(const std::string& key) const;

  /// Declares `key`; true when it is present (never in a dry run).
  bool has(const std::string& key);
  double number(const std::string& key, double fallback, const Range& range);
  double required_number(const std::string& key, const Range& range);
  std::optional<double> optional_number(const std::string& key, const Range& range = {});
  int integer(const std::string& key, int fallback, int min_value, int max_value = INT_MAX);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  std::string required_string(const std::string& key);
  /// A list of distinct strings, each one of `options` (the list may be empty).
  std::vector<std::string> string_list(const std::string& key,
                                       const std::vector<std::string>& fallback,
                                       const std::vector<std::string>& options);
  /// A string that must be one of `options`; `fallback` empty makes the key required.
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& options);
  Vec2 pair(const std::string& key, Vec2 fallback);
  /// A required list of [x, z] pairs with at least `min_count` and at most kMaxPoints items.
  std::vector<Vec2> points(const std::string& key, std::size_t min_count);
  std::optional<std::vector<Vec2>> optional_points(const std::string& key, std::size_t min_count);
  /// A nested mapping, if present (always, as a dry reader, in a dry run).
  std::optional<MapReader> map(const std::string& key);
  /// Calls `item` for each mapping in the list under `key` (once, dry, in a dry run).
  void list(const std::string& key, bool required,
            const std::function<void(MapReader& item, int index)>& item);

  /// Throws InputError for `key` of this mapping (at the key's value, or the mapping itself).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  /// Throws "required key missing" for `key`, or, when the mapping holds an unknown key that
  /// looks like a misspelling of it, "unknown key; did you mean ..." at that key.
  [[noreturn]] void fail_missing(const std::string& key) const;
  /// Reports the first key that no accessor declared.
  void finish() const;

 private:
  struct Entry {
    YAML::Node key, value;
  };
  void declare(const std::string& key);
  const Entry* find(const std::string& key) const;
  const Entry& require(const std::string& key) const;

  const SourceContext* ctx_ = nullptr;
  std::vector<std::string>* keys_ = nullptr;
  YAML::Node node_;
  std::string path_;
  std::map<std::string, Entry> entries_;
  std::vector<std::string> entry_order_;
  std::vector<std::string> declared_;
};

/// Converters of a single value node; `path` names it in messages.
double to_number(const SourceContext& ctx, const YAML::Node& node, const std::string& path);
int to_integer(const SourceContext& ctx, const YAML::Node& node, const std::string& path);
bool to_boolean(const SourceContext& ctx, const YAML::Node& node, const std::string& path);
std::string to_string(const SourceContext& ctx, const YAML::Node& node, const std::string& path);
Vec2 to_pair(const SourceContext& ctx, const YAML::Node& node, const std::string& path);

}  // namespace hywave::io_detail
