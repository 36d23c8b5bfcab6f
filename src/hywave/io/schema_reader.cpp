// The schema reader of io/schema_reader.hpp: value conversion, range checks, unknown-key
// detection with suggestions, and the dry run that lists key paths.
#include "hywave/io/schema_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <functional>

#include "hywave/errors.hpp"

namespace hywave::io_detail {

namespace {

/// How a node looks, for "expected ..., got ..." messages.
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "an empty value";
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list";
  std::string s = node.Scalar();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return "'" + s + "'";
}

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + item;
  return s;
}

}  // namespace

// ---- SourceContext ---------------------------------------------------------------------------

void SourceContext::add_override_node(const YAML::Node& node) {
  // Iterative walk with a visited check: an override value is user text, may be nested deeply
  // and, through an alias ("&a [*a]"), may even contain itself.
  std::vector<YAML::Node> stack{node};
  while (!stack.empty()) {
    YAML::Node n = stack.back();
    stack.pop_back();
    if (from_override(n)) continue;
    override_nodes_.push_back(n);
    if (n.IsSequence()) {
      for (const auto& child : n) stack.push_back(child);
    } else if (n.IsMap()) {
      for (const auto& kv : n) {
        stack.push_back(kv.first);
        stack.push_back(kv.second);
      }
    }
  }
}

bool SourceContext::from_override(const YAML::Node& node) const {
  return std::any_of(override_nodes_.begin(), override_nodes_.end(),
                     [&](const YAML::Node& o) { return o.is(node); });
}

bool SourceContext::is_known_key(const std::string& key_path) const {
  if (known_keys_.empty()) return true;
  std::string schema_path;  // "probes[2].x" -> "probes[].x"
  for (std::size_t i = 0; i < key_path.size(); ++i) {
    schema_path += key_path[i];
    if (key_path[i] == '[') {
      while (i + 1 < key_path.size() && key_path[i + 1] != ']') ++i;
    }
  }
  return std::find(known_keys_.begin(), known_keys_.end(), schema_path) != known_keys_.end();
}

int SourceContext::line_of(const YAML::Node& node) const {
  if (from_override(node)) return 0;
  const int line = node.Mark().line;
  return line >= 0 ? line + 1 : 0;
}

void SourceContext::fail(const YAML::Node& node, const std::string& key_path,
                         const std::string& message) const {
  if (from_override(node)) throw InputError("--set", 0, key_path, message);
  throw InputError(file_, line_of(node), key_path, message);
}

// ---- Range -----------------------------------------------------------------------------------

bool Range::contains(double v) const {
  if (lo && (lo_inclusive ? v < *lo : v <= *lo)) return false;
  if (hi && (hi_inclusive ? v > *hi : v >= *hi)) return false;
  return true;
}

std::string Range::describe() const {
  if (lo && hi) {
    return fmt::format("in {}{}, {}{}", lo_inclusive ? "[" : "(", format_number(*lo),
                       format_number(*hi), hi_inclusive ? "]" : ")");
  }
  if (lo) return fmt::format("{} {}", lo_inclusive ? ">=" : ">", format_number(*lo));
  if (hi) return fmt::format("{} {}", hi_inclusive ? "<=" : "<", format_number(*hi));
  return "any number";
}

Range greater_than(double lo) { return Range{lo, std::nullopt, false, true}; }
Range at_least(double lo) { return Range{lo, std::nullopt, true, true}; }
Range between(double lo, bool lo_inclusive, double hi, bool hi_inclusive) {
  return Range{lo, hi, lo_inclusive, hi_inclusive};
}

std::string format_number(double v) { return fmt::format("{}", v); }

int edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

// ---- value converters ------------------------------------------------------------------------

double to_number(const SourceContext& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) ctx.fail(node, path, "expected a number, got " + describe(node));
  std::string s = node.Scalar();
  const std::string lower = [&] {
    std::string t = s;
    std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
    return t;
  }();
  if (lower == ".inf" || lower == "+.inf" || lower == "-.inf" || lower == ".nan") {
    ctx.fail(node, path, "must be finite (got '" + s + "')");
  }
  std::string_view text = s;
  if (text.size() > 1 && text[0] == '+' && text[1] != '-') text.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || end != text.data() + text.size() ||
      (ec != std::errc() && ec != std::errc::result_out_of_range)) {
    ctx.fail(node, path, "expected a number, got " + describe(node));
  }
  if (ec == std::errc::result_out_of_range && std::abs(v) < 1.0) v = 0.0;  // underflow
  if (!std::isfinite(v) || ec == std::errc::result_out_of_range) {
    ctx.fail(node, path, "must be finite (got '" + s + "')");
  }
  return v;
}

int to_integer(const SourceContext& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) ctx.fail(node, path, "expected an integer, got " + describe(node));
  std::string_view text = node.Scalar();
  if (text.size() > 1 && text[0] == '+' && text[1] != '-') text.remove_prefix(1);
  long long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || end != text.data() + text.size() || ec == std::errc::invalid_argument) {
    ctx.fail(node, path, "expected an integer, got " + describe(node));
  }
  if (ec == std::errc::result_out_of_range || v < INT_MIN || v > INT_MAX) {
    ctx.fail(node, path, "integer out of range (got '" + node.Scalar() + "')");
  }
  return static_cast<int>(v);
}

bool to_boolean(const SourceContext& ctx, const YAML::Node& node, const std::string& path) {
  bool v = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) {
    ctx.fail(node, path, "expected true or false, got " + describe(node));
  }
  return v;
}

std::string to_string(const SourceContext& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) ctx.fail(node, path, "expected a string, got " + describe(node));
  return node.Scalar();
}

Vec2 to_pair(const SourceContext& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() != 2) {
    ctx.fail(node, path, "expected a pair [x, z], got " + describe(node));
  }
  return {to_number(ctx, node[0], path + "[0]"), to_number(ctx, node[1], path + "[1]")};
}

// ---- MapReader -------------------------------------------------------------------------------

MapReader::MapReader(const SourceContext& ctx, const YAML::Node& node, std::string path)
    : ctx_(&ctx), node_(node), path_(std::move(path)) {
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) {
    ctx.fail(node, path_, "expected a mapping (key: value lines), got " + describe(node));
  }
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) ctx.fail(kv.first, path_, "keys must be plain names");
    const std::string key = kv.first.Scalar();
    if (entries_.count(key)) ctx.fail(kv.first, key_path(key), "duplicate key");
    entries_.emplace(key, Entry{kv.first, kv.second});
    entry_order_.push_back(key);
  }
}

MapReader::MapReader(std::vector<std::string>& keys, std::string path)
    : keys_(&keys), path_(std::move(path)) {}

std::string MapReader::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void MapReader::declare(const std::string& key) {
  declared_.push_back(key);
  if (keys_ && std::find(keys_->begin(), keys_->end(), key_path(key)) == keys_->end()) {
    keys_->push_back(key_path(key));
  }
}

const MapReader::Entry* MapReader::find(const std::string& key) const {
  const auto it = entries_.find(key);
  return it == entries_.end() ? nullptr : &it->second;
}

const MapReader::Entry& MapReader::require(const std::string& key) const {
  const Entry* e = find(key);
  if (!e) fail_missing(key);
  return *e;
}

void MapReader::fail(const std::string& key, const std::string& message) const {
  const Entry* e = find(key);
  ctx_->fail(e ? e->value : node_, key.empty() ? path_ : key_path(key), message);
}

bool MapReader::has(const std::string& key) {
  declare(key);
  return find(key) != nullptr;
}

double MapReader::number(const std::string& key, double fallback, const Range& range) {
  return optional_number(key, range).value_or(fallback);
}

double MapReader::required_number(const std::string& key, const Range& range) {
  declare(key);
  if (dry_run()) return 0.0;
  require(key);
  return *optional_number(key, range);
}

std::optional<double> MapReader::optional_number(const std::string& key, const Range& range) {
  declare(key);
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  const double v = to_number(*ctx_, e->value, key_path(key));
  if (!range.contains(v)) {
    fail(key, fmt::format("must be {} (got {})", range.describe(), format_number(v)));
  }
  return v;
}

int MapReader::integer(const std::string& key, int fallback, int min_value, int max_value) {
  declare(key);
  const Entry* e = find(key);
  if (!e) return fallback;
  const int v = to_integer(*ctx_, e->value, key_path(key));
  if (v < min_value) fail(key, fmt::format("must be >= {} (got {})", min_value, v));
  if (v > max_value) fail(key, fmt::format("must be <= {} (got {})", max_value, v));
  return v;
}

bool MapReader::boolean(const std::string& key, bool fallback) {
  declare(key);
  const Entry* e = find(key);
  return e ? to_boolean(*ctx_, e->value, key_path(key)) : fallback;
}

std::string MapReader::string(const std::string& key, const std::string& fallback) {
  declare(key);
  const Entry* e = find(key);
  return e ? to_string(*ctx_, e->value, key_path(key)) : fallback;
}

std::string MapReader::required_string(const std::string& key) {
  declare(key);
  if (dry_run()) return "";
  return to_string(*ctx_, require(key).value, key_path(key));
}

std::string MapReader::choice(const std::string& key, const std::string& fallback,
                              const std::vector<std::string>& options) {
  const std::string v = fallback.empty() ? required_string(key) : string(key, fallback);
  if (dry_run()) return fallback;
  if (std::find(options.begin(), options.end(), v) == options.end()) {
    fail(key, "expected one of: " + join(options));
  }
  return v;
}

std::vector<std::string> MapReader::string_list(const std::string& key,
                                                const std::vector<std::string>& fallback,
                                                const std::vector<std::string>& options) {
  declare(key);
  const Entry* e = find(key);
  if (!e) return fallback;
  if (!e->value.IsSequence()) fail(key, "expected a list, got " + describe(e->value));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < e->value.size(); ++i) {
    const YAML::Node item = e->value[i];
    const std::string path = fmt::format("{}[{}]", key_path(key), i);
    const std::string v = to_string(*ctx_, item, path);
    if (std::find(options.begin(), options.end(), v) == options.end())
      ctx_->fail(item, path, "expected one of: " + join(options));
    if (std::find(out.begin(), out.end(), v) != out.end())
      ctx_->fail(item, path, "'" + v + "' is listed twice");
    out.push_back(v);
  }
  return out;
}

Vec2 MapReader::pair(const std::string& key, Vec2 fallback) {
  declare(key);
  const Entry* e = find(key);
  return e ? to_pair(*ctx_, e->value, key_path(key)) : fallback;
}

std::vector<Vec2> MapReader::points(const std::string& key, std::size_t min_count) {
  declare(key);
  if (dry_run()) return {};
  require(key);
  return *optional_points(key, min_count);
}

std::optional<std::vector<Vec2>> MapReader::optional_points(const std::string& key,
                                                            std::size_t min_count) {
  declare(key);
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  if (!e->value.IsSequence()) {
    fail(key, "expected a list of [x, z] pairs, got " + describe(e->value));
  }
  if (e->value.size() < min_count) {
    fail(key, fmt::format("needs at least {} points (got {})", min_count, e->value.size()));
  }
  if (e->value.size() > kMaxPoints) {
    fail(key, fmt::format("at most {} points (got {})", kMaxPoints, e->value.size()));
  }
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i < e->value.size(); ++i) {
    pts.push_back(to_pair(*ctx_, e->value[i], fmt::format("{}[{}]", key_path(key), i)));
  }
  return pts;
}

std::optional<MapReader> MapReader::map(const std::string& key) {
  declare(key);
  if (dry_run()) return MapReader(*keys_, key_path(key));
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  return MapReader(*ctx_, e->value, key_path(key));
}

void MapReader::list(const std::string& key, bool required,
                     const std::function<void(MapReader&, int)>& item) {
  declare(key);
  if (dry_run()) {
    MapReader dry(*keys_, key_path(key) + "[]");
    item(dry, 0);
    return;
  }
  const Entry* e = required ? &require(key) : find(key);
  if (!e || (!required && e->value.IsNull())) return;
  if (!e->value.IsSequence()) fail(key, "expected a list, got " + describe(e->value));
  if (required && e->value.size() == 0) fail(key, "needs at least one item");
  for (std::size_t i = 0; i < e->value.size(); ++i) {
    MapReader r(*ctx_, e->value[i], fmt::format("{}[{}]", key_path(key), i));
    item(r, static_cast<int>(i));
  }
}

namespace {
/// A key close enough to `candidate` to be a misspelling of it.
bool looks_like(const std::string& key, const std::string& candidate) {
  const int close = std::max<int>(1, static_cast<int>(std::min(key.size(), candidate.size())) / 3);
  return edit_distance(key, candidate) <= close;
}
}  // namespace

void MapReader::fail_missing(const std::string& key) const {
  for (const auto& k : entry_order_) {
    if (k == key || !looks_like(k, key) || ctx_->is_known_key(key_path(k))) continue;
    const Entry& e = entries_.at(k);
    ctx_->fail(e.key.Mark().line >= 0 ? e.key : e.value, key_path(k),
               "unknown key; did you mean '" + key + "'?");
  }
  fail(key, "required key missing");
}

void MapReader::finish() const {
  if (dry_run()) return;
  for (const auto& key : entry_order_) {
    if (std::find(declared_.begin(), declared_.end(), key) != declared_.end()) continue;
    std::string best;
    int best_distance = INT_MAX;
    for (const auto& d : declared_) {
      const int dist = edit_distance(key, d);
      if (dist < best_distance) best_distance = dist, best = d;
    }
    std::vector<std::string> valid;
    for (const auto& d : declared_) {
      if (std::find(valid.begin(), valid.end(), d) == valid.end()) valid.push_back(d);
    }
    const std::string message = !best.empty() && looks_like(key, best)
                                    ? "unknown key; did you mean '" + best + "'?"
                                    : "unknown key (valid keys: " + join(valid) + ")";
    const Entry& e = entries_.at(key);
    // A key created by an override has no position; its value knows where it came from.
    ctx_->fail(e.key.Mark().line >= 0 ? e.key : e.value, key_path(key), message);
  }
}

}  // namespace hywave::io_detail
