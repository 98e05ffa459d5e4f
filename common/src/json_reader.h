// Strict reading of a scene's JSON (common/src, private): duplicate keys and unparsable numbers
// are errors naming the key, every value is read by dotted path with its type and range checked,
// and a key that nothing read is an unknown key.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace usm::detail
{
using nlohmann::json;

/// Reads typed values by dotted path, records which keys were read, and reports every error with
/// the key and the file. Keys never read are unknown keys.
class Reader
{
public:
  Reader(json root, std::string file, std::set<std::string> overridden)
    : root_(std::move(root)), file_(std::move(file)), overridden_(std::move(overridden))
  {}

  bool has(const std::string &path) const { return find(path) != nullptr; }

  double number(const std::string &path, double lo, double hi,
                std::optional<double> fallback = std::nullopt, bool open_lo = false);

  int integer(const std::string &path, int lo, int hi, std::optional<int> fallback = std::nullopt);

  bool boolean(const std::string &path, std::optional<bool> fallback = std::nullopt);

  std::string choice(const std::string &path, const std::vector<std::string> &options,
                     std::optional<std::string> fallback = std::nullopt);

  std::string string(const std::string &path);

  std::vector<double> numbers(const std::string &path, double lo, double hi,
                              std::vector<double> fallback);

  std::vector<int> integers(const std::string &path, int lo, int hi, std::vector<int> fallback);

  /// An object whose presence switches something on (a model or a study).
  bool section(const std::string &path);

  /// Every key present in the file but never read is an error.
  void reject_unknown() const { walk(root_, ""); }

  [[noreturn]] void fail(const std::string &path, const std::string &what) const;

private:
  const json *find(const std::string &path) const;

  const json *get(const std::string &path, bool optional);

  void walk(const json &node, const std::string &prefix) const;

  json                  root_;
  std::string           file_;
  std::set<std::string> overridden_;
  std::set<std::string> read_;
};

/// Parses JSON text strictly into `out` (duplicate keys rejected); returns the reason where it is
/// not valid.
std::optional<std::string> parse_strict(const std::string &text, json &out);
} // namespace usm::detail
