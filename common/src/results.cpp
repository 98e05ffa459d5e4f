#include <usm/results.hpp>

#include <sys/resource.h>

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <unistd.h>

namespace usm
{
namespace fs = std::filesystem;

namespace
{
bool writer = true;
}
void set_writer(const bool is) { writer = is; }
bool is_writer() { return writer; }

double peak_memory_mib()
{
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0; // Linux: kilobytes
}

void write_atomically(const std::string &path, const std::string &content)
{
  if (!writer)
    return;
  const fs::path target(path);
  if (target.has_parent_path())
    fs::create_directories(target.parent_path());
  const fs::path tmp = target.string() + fmt::format(".tmp{}", ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out)
      throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
    out << content;
    out.flush();
    if (!out)
      throw std::runtime_error(fmt::format("error writing {}", tmp.string()));
  }
  fs::rename(tmp, target);
}

void Table::add(std::vector<double> row)
{
  if (row.size() != columns.size())
    throw std::logic_error("Table::add: row size does not match the columns");
  rows.push_back(std::move(row));
}

std::string Table::csv() const
{
  std::string s = fmt::format("{}\n", fmt::join(columns, ","));
  for (const auto &r : rows)
  {
    for (std::size_t i = 0; i < r.size(); ++i)
      s += fmt::format(i ? ",{:.10g}" : "{:.10g}", r[i]);
    s += '\n';
  }
  return s;
}

std::vector<double> Table::column(const std::string &name) const
{
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name)
    {
      std::vector<double> c;
      for (const auto &r : rows)
        c.push_back(r[i]);
      return c;
    }
  throw std::logic_error("Table::column: no column " + name);
}

void write_csv(const std::string &path, const Table &table) { write_atomically(path, table.csv()); }

void write_json(const std::string &path, const nlohmann::json &value)
{
  write_atomically(path, value.dump(2) + "\n");
}

bool write_plot(const std::string &png_path, const Plot &plot)
{
  if (!writer)
    return false;
  static const bool have_gnuplot = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  if (!have_gnuplot)
  {
    static bool warned = false;
    if (!warned)
      std::cerr << "warning: gnuplot not found, plots are skipped\n";
    warned = true;
    return false;
  }
  const fs::path png(png_path);
  const std::string stem = png.parent_path() / png.stem();
  std::string script = fmt::format(
    "set terminal pngcairo size 900,600 noenhanced font 'sans,11'\nset output '{}.tmp.png'\n"
    "set title '{}'\nset xlabel '{}'\nset ylabel '{}'\nset grid\nset key outside right\n{}\nplot ",
    stem, plot.title, plot.x_label, plot.y_label, plot.extra);
  for (std::size_t i = 0; i < plot.curves.size(); ++i)
  {
    const Curve &c = plot.curves[i];
    const std::string data = fmt::format("{}.curve{}.dat", stem, i);
    std::string body = fmt::format("# {} {}\n", c.x, c.y);
    const auto xs = c.table->column(c.x), ys = c.table->column(c.y);
    for (std::size_t j = 0; j < xs.size(); ++j)
      body += std::isfinite(ys[j]) ? fmt::format("{:.10g} {:.10g}\n", xs[j] * c.x_scale, ys[j] * c.y_scale)
                                   : std::string("\n");
    write_atomically(data, body);
    script += fmt::format("{}'{}' using 1:2 with {} lw 2 title '{}'", i ? ", " : "", data, c.style, c.title);
  }
  script += "\n";
  const std::string script_path = stem + ".gp";
  write_atomically(script_path, script);
  const int rc = std::system(fmt::format("gnuplot '{}' 2>/dev/null", script_path).c_str());
  if (rc != 0 || !fs::exists(stem + ".tmp.png"))
    return false;
  fs::rename(stem + ".tmp.png", png_path);
  for (std::size_t i = 0; i < plot.curves.size(); ++i)
    fs::remove(fmt::format("{}.curve{}.dat", stem, i));
  fs::remove(script_path);
  return true;
}

void progress(const std::string &message)
{
  if (writer)
    std::cerr << "[usm] " << message << std::endl;
}
} // namespace usm
