// Result writing shared by all programs: atomic files, CSV tables, summary JSON, gnuplot PNGs.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace usm
{
/// Writes `content` to `path` through a temporary file and a rename, so that an interrupted run
/// never leaves a half-written file. Creates missing parent directories.
/// On failure the temporary is removed and an IOError names the file.
void write_atomically(const std::string &path, const std::string &content);

/// Every file write_atomically wrote is recorded: output_mark() before a study, and
/// discard_outputs_since(mark) when it fails, so that a failed study leaves no CSV or PNG behind.
std::size_t output_mark();
void        discard_outputs_since(std::size_t mark);

/// Removes result files of an earlier run (e.g. summary.json) from the output folder before a new
/// run writes there, so that a failed or killed rerun never leaves an old summary beside new files.
void remove_stale_results(const std::string &out_dir, const std::vector<std::string> &names);

/// Under mpirun every rank runs the same computation; only the writer (rank 0) writes files,
/// plots and progress. Default: writer.
void set_writer(bool is_writer);
bool is_writer();

/// Peak resident memory of this process so far [MiB] (getrusage), for the summaries' cost figures.
double peak_memory_mib();

/// A table with named columns, written as CSV with a header line.
struct Table
{
  std::vector<std::string>         columns;
  std::vector<std::vector<double>> rows;

  explicit Table(std::vector<std::string> names) : columns(std::move(names)) {}
  void add(std::vector<double> row);
  std::string csv() const;
  std::vector<double> column(const std::string &name) const;
};

void write_csv(const std::string &path, const Table &table);
void write_json(const std::string &path, const nlohmann::json &value);

/// One curve of a plot: a data file written next to the PNG, the columns to plot and a title.
struct Curve
{
  const Table *table;
  std::string  x, y;
  std::string  title;
  double       x_scale = 1.0, y_scale = 1.0;
  std::string  style   = "lines";
};

struct Plot
{
  std::string        title, x_label, y_label;
  std::vector<Curve> curves;
  std::string        extra; ///< further gnuplot commands (e.g. "set yrange [0:*]")
};

/// Renders a PNG through gnuplot. Plotting is best effort: without gnuplot a warning is printed
/// and the data files are still written. Returns whether a PNG was written.
bool write_plot(const std::string &png_path, const Plot &plot);

/// A scattered heat map: the points (x, y) of a table coloured by a third column (samples on no
/// common grid, e.g. a contact zone that differs per radius).
struct HeatMap
{
  std::string  title, x_label, y_label, colour_label;
  const Table *table;
  std::string  x, y, z;
  double       x_scale = 1.0, y_scale = 1.0, z_scale = 1.0;
};

/// Renders a HeatMap as PNG through gnuplot (best effort, as write_plot).
bool write_heat_map(const std::string &png_path, const HeatMap &map);

/// Progress line on stderr (long runs show what they do).
void progress(const std::string &message);
} // namespace usm
