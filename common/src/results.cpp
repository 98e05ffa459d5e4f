#include <usm/exit_status.hpp>
#include <usm/process.hpp>
#include <usm/results.hpp>

#include <sys/resource.h>

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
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

namespace
{
/// Files written by this process, in order, so that a failed study can take back its own.
std::vector<std::string> &written_files()
{
  static std::vector<std::string> files;
  return files;
}
} // namespace

void write_atomically(const std::string &path, const std::string &content)
{
  if (!writer)
    return;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path())
  {
    fs::create_directories(target.parent_path(), ec);
    if (ec)
      throw IOError(fmt::format("cannot create folder {}: {}", target.parent_path().string(), ec.message()));
  }
  const fs::path tmp = target.string() + fmt::format(".tmp{}", ::getpid());
  bool ok = false;
  {
    std::ofstream out(tmp, std::ios::binary);
    if (out)
    {
      out << content;
      out.flush();
      ok = static_cast<bool>(out);
    }
  }
  if (ok)
  {
    fs::rename(tmp, target, ec);
    ok = !ec;
  }
  if (!ok)
  {
    fs::remove(tmp, ec); // no debris: a failed write leaves neither the temporary nor a partial file
    throw IOError(fmt::format("cannot write {}", target.string()));
  }
  written_files().push_back(target.string());
}

std::size_t output_mark() { return written_files().size(); }

void discard_outputs_since(const std::size_t mark)
{
  auto &files = written_files();
  std::error_code ec;
  for (std::size_t i = mark; i < files.size(); ++i)
    fs::remove(files[i], ec);
  if (mark < files.size())
    files.resize(mark);
}

void remove_stale_results(const std::string &out_dir, const std::vector<std::string> &names)
{
  if (!writer)
    return;
  std::error_code ec;
  for (const auto &n : names)
    fs::remove(fs::path(out_dir) / n, ec);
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

namespace
{
/// A gnuplot single-quoted string: '' stands for a quote, and no line break can end the command.
std::string gnuplot_quoted(const std::string &text)
{
  std::string q = "'";
  for (const char ch : text)
  {
    if (ch == '\'')
      q += "''";
    else if (ch == '\n' || ch == '\r' || ch == '\0')
      q += ' ';
    else
      q += ch;
  }
  return q + "'";
}
} // namespace

namespace
{
/// Runs a gnuplot script in a private scratch folder with fixed names: no output path or scene text
/// reaches gnuplot's command language, and a killed run leaves nothing half-made in the output
/// folder. gnuplot is started with an argument vector, never a shell. `body(dir)` writes the data
/// files into dir and returns the script after the terminal and output lines.
bool render_png(const std::string &png_path, const std::function<std::string(const std::string &)> &body)
{
  if (!writer)
    return false;
  static const bool have_gnuplot = executable_exists("gnuplot");
  if (!have_gnuplot)
  {
    static bool warned = false;
    if (!warned)
      std::cerr << "warning: gnuplot not found, plots are skipped\n";
    warned = true;
    return false;
  }
  const ScratchDirectory scratch;
  const std::string      dir = scratch.path();
  const std::string script = fmt::format("set terminal pngcairo size 900,600 noenhanced font 'sans,11'\nset output {}\n",
                                         gnuplot_quoted(dir + "/plot.png")) + body(dir) + "\n";
  const std::string script_path = dir + "/plot.gp";
  std::ofstream(script_path) << script;
  if (run_process({"gnuplot", script_path}).exit_status != 0 || !fs::exists(dir + "/plot.png"))
    return false;
  std::ifstream png(dir + "/plot.png", std::ios::binary);
  std::stringstream bytes;
  bytes << png.rdbuf();
  write_atomically(png_path, bytes.str());
  return true;
}
} // namespace

bool write_plot(const std::string &png_path, const Plot &plot)
{
  return render_png(png_path, [&](const std::string &dir) {
    std::string script = fmt::format("set title {}\nset xlabel {}\nset ylabel {}\nset grid\nset key outside right\n{}\nplot ",
                                      gnuplot_quoted(plot.title), gnuplot_quoted(plot.x_label),
                                      gnuplot_quoted(plot.y_label), plot.extra);
    for (std::size_t i = 0; i < plot.curves.size(); ++i)
    {
      const Curve &c = plot.curves[i];
      const std::string data = fmt::format("{}/curve{}.dat", dir, i);
      std::string body = fmt::format("# {} {}\n", c.x, c.y);
      const auto xs = c.table->column(c.x), ys = c.table->column(c.y);
      for (std::size_t j = 0; j < xs.size(); ++j)
        body += std::isfinite(ys[j]) ? fmt::format("{:.10g} {:.10g}\n", xs[j] * c.x_scale, ys[j] * c.y_scale)
                                     : std::string("\n");
      std::ofstream(data) << body;
      script += fmt::format("{}{} using 1:2 with {} lw 2 title {}", i ? ", " : "", gnuplot_quoted(data), c.style,
                            gnuplot_quoted(c.title));
    }
    return script;
  });
}

bool write_heat_map(const std::string &png_path, const HeatMap &map)
{
  return render_png(png_path, [&](const std::string &dir) {
    const std::string data = dir + "/map.dat";
    std::string body = fmt::format("# {} {} {}\n", map.x, map.y, map.z);
    const auto xs = map.table->column(map.x), ys = map.table->column(map.y), zs = map.table->column(map.z);
    for (std::size_t j = 0; j < xs.size(); ++j)
      if (std::isfinite(zs[j]))
        body += fmt::format("{:.10g} {:.10g} {:.10g}\n", xs[j] * map.x_scale, ys[j] * map.y_scale, zs[j] * map.z_scale);
    std::ofstream(data) << body;
    return fmt::format("set title {}\nset xlabel {}\nset ylabel {}\nset cblabel {}\nset palette rgb 33,13,10\n"
                       "unset key\nplot {} using 1:2:3 with points pt 5 ps 0.6 lc palette z",
                       gnuplot_quoted(map.title), gnuplot_quoted(map.x_label), gnuplot_quoted(map.y_label),
                       gnuplot_quoted(map.colour_label), gnuplot_quoted(data));
  });
}

void progress(const std::string &message)
{
  if (writer)
    std::cerr << "[usm] " << message << std::endl;
}
} // namespace usm
