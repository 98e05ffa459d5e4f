// Strict reading of a scene's JSON (see json_reader.h).
#include "json_reader.h"

#include <usm/scene.hpp>

#include <fmt/format.h>

#include <cmath>
#include <sstream>

namespace usm::detail
{
double Reader::number(const std::string &path, double lo, double hi,
              std::optional<double> fallback, bool open_lo)
{
  const json *v = get(path, fallback.has_value());
  if (!v)
    return *fallback;
  if (!v->is_number())
    fail(path, "expected a number, got " + std::string(v->type_name()));
  const double x = v->get<double>();
  if (!std::isfinite(x) || x < lo || x > hi || (open_lo && x == lo))
    fail(path, fmt::format("value {} out of range {}{}, {}]", x, open_lo ? "(" : "[", lo, hi));
  return x;
}

int Reader::integer(const std::string &path, int lo, int hi, std::optional<int> fallback)
{
  const json *v = get(path, fallback.has_value());
  if (!v)
    return *fallback;
  if (!v->is_number_integer())
    fail(path, "expected an integer, got " + std::string(v->type_name()));
  // an unsigned value beyond long long would wrap: compare as written
  if (v->is_number_unsigned() && v->get<unsigned long long>() > static_cast<unsigned long long>(hi))
    fail(path, fmt::format("value {} out of range [{}, {}]", v->dump(), lo, hi));
  const auto x = v->get<long long>();
  if (x < lo || x > hi)
    fail(path, fmt::format("value {} out of range [{}, {}]", x, lo, hi));
  return static_cast<int>(x);
}

bool Reader::boolean(const std::string &path, std::optional<bool> fallback)
{
  const json *v = get(path, fallback.has_value());
  if (!v)
    return *fallback;
  if (!v->is_boolean())
    fail(path, "expected true or false, got " + std::string(v->type_name()));
  return v->get<bool>();
}

std::string Reader::choice(const std::string &path, const std::vector<std::string> &options,
                   std::optional<std::string> fallback)
{
  const json *v = get(path, fallback.has_value());
  if (!v)
    return *fallback;
  if (!v->is_string())
    fail(path, "expected a string, got " + std::string(v->type_name()));
  const auto s = v->get<std::string>();
  for (const auto &o : options)
    if (o == s)
      return s;
  fail(path, fmt::format("'{}' is not one of: {}", s, fmt::join(options, ", ")));
}

std::string Reader::string(const std::string &path)
{
  const json *v = get(path, false);
  if (!v->is_string() || v->get<std::string>().empty())
    fail(path, "expected a non-empty string");
  return v->get<std::string>();
}

std::vector<double> Reader::numbers(const std::string &path, double lo, double hi,
                            std::vector<double> fallback)
{
  const json *v = get(path, true);
  if (!v)
    return fallback;
  if (!v->is_array() || v->empty())
    fail(path, "expected a non-empty array of numbers");
  std::vector<double> out;
  for (const auto &e : *v)
  {
    if (!e.is_number())
      fail(path, "expected an array of numbers");
    const double x = e.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
      fail(path, fmt::format("entry {} out of range [{}, {}]", x, lo, hi));
    out.push_back(x);
  }
  return out;
}

std::vector<int> Reader::integers(const std::string &path, int lo, int hi, std::vector<int> fallback)
{
  const json *v = get(path, true);
  if (!v)
    return fallback;
  if (!v->is_array() || v->empty())
    fail(path, "expected a non-empty array of integers");
  std::vector<int> out;
  for (const auto &e : *v)
  {
    if (!e.is_number_integer() ||
        (e.is_number_unsigned() && e.get<unsigned long long>() > static_cast<unsigned long long>(hi)) ||
        e.get<long long>() < lo || e.get<long long>() > hi)
      fail(path, fmt::format("entries must be integers in [{}, {}]", lo, hi));
    out.push_back(e.get<int>());
  }
  return out;
}

bool Reader::section(const std::string &path)
{
  const json *v = find(path);
  if (!v)
    return false;
  if (!v->is_object())
    fail(path, "expected an object");
  read_.insert(path);
  return true;
}

void Reader::fail(const std::string &path, const std::string &what) const
{
  const std::string origin = overridden_.count(path) ? " (set by --set)" : "";
  throw SceneError(fmt::format("{}: key '{}'{}: {}", file_, path, origin, what));
}

const json *Reader::find(const std::string &path) const
{
  const json *node = &root_;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.'))
  {
    if (!node->is_object() || !node->contains(part))
      return nullptr;
    node = &(*node)[part];
  }
  return node;
}

const json *Reader::get(const std::string &path, bool optional)
{
  const json *v = find(path);
  if (!v && !optional)
    fail(path, "missing required key");
  if (v)
    read_.insert(path);
  return v;
}

void Reader::walk(const json &node, const std::string &prefix) const
{
  for (auto it = node.begin(); it != node.end(); ++it)
  {
    const std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
    const bool known = read_.count(path) > 0;
    if (it.value().is_object() && (known || !it.value().empty()))
      walk(it.value(), path);
    else if (!known)
      fail(path, "unknown key");
  }
}

namespace
{
/// Builds the scene's JSON like json::parse, and also rejects duplicate keys (json::parse keeps the
/// last one silently) and names the key being read when the text is not valid (e.g. 1e400).
class StrictJson : public nlohmann::json_sax<json>
{
public:
  json        root;
  std::string error;             ///< empty: parsed
  bool        duplicate = false; ///< the error is a duplicate key (valid JSON syntax, but ambiguous)

  bool null() override { return add(nullptr); }
  bool boolean(bool v) override { return add(v); }
  bool number_integer(number_integer_t v) override { return add(v); }
  bool number_unsigned(number_unsigned_t v) override { return add(v); }
  bool number_float(number_float_t v, const string_t &) override { return add(v); }
  bool string(string_t &v) override { return add(v); }
  bool binary(binary_t &v) override { return add(json::binary(v)); }
  bool start_object(std::size_t) override { return open(json::object()); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t &k) override
  {
    Level &l = levels_.back();
    if (!l.keys.insert(k).second)
    {
      l.key = k;
      error = fmt::format("key '{}': given twice (duplicate keys are ambiguous)", path());
      duplicate = true;
      return false;
    }
    l.key = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string &, const nlohmann::detail::exception &ex) override
  {
    std::string what = ex.what();
    if (const auto b = what.find("] "); what.rfind("[json.exception", 0) == 0 && b != std::string::npos)
      what = what.substr(b + 2);
    const std::string where = path();
    error = where.empty() ? what : fmt::format("key '{}': {}", where, what);
    return false;
  }

private:
  struct Level
  {
    json                 *node;
    std::set<std::string> keys;
    std::string           key;     ///< current key (objects)
    std::size_t           index = 0; ///< next index (arrays)
  };
  std::vector<Level> levels_;

  std::string path() const
  {
    std::string p;
    for (const Level &l : levels_)
    {
      if (l.node->is_object() && !l.key.empty())
        p += (p.empty() ? "" : ".") + l.key;
      else if (l.node->is_array())
        p += fmt::format("[{}]", l.index);
    }
    return p;
  }
  json *place(json v)
  {
    if (levels_.empty())
    {
      root = std::move(v);
      return &root;
    }
    Level &l = levels_.back();
    if (l.node->is_object())
      return &((*l.node)[l.key] = std::move(v));
    l.node->push_back(std::move(v));
    ++l.index;
    return &l.node->back();
  }
  bool add(json v)
  {
    place(std::move(v));
    return true;
  }
  bool open(json container)
  {
    levels_.push_back({place(std::move(container)), {}, {}, 0});
    return true;
  }
  bool close()
  {
    levels_.pop_back();
    return true;
  }
};
} // namespace

std::optional<std::string> parse_strict(const std::string &text, json &out)
{
  StrictJson sax;
  if (!json::sax_parse(text, &sax) || !sax.error.empty())
    return sax.duplicate ? sax.error : "not valid JSON: " + (sax.error.empty() ? std::string("parse error") : sax.error);
  out = std::move(sax.root);
  return std::nullopt;
}
} // namespace usm::detail
