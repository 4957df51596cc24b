#include "tandem/sweep/plots.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

namespace tandem::sweep {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kMaxSeries = 8;

std::optional<double> number(const std::string& s) {
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

// A gnuplot single-quoted string (titles, labels).
std::string q(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\n' || c == '\r') out.push_back(' ');
    else out.push_back(c);
    if (c == '\'') out.push_back('\'');
  }
  return out + "'";
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

struct Row {
  std::vector<std::string> f;
};

struct Table {
  std::map<std::string, std::size_t> col;
  std::vector<Row> rows;
  const std::string& at(const Row& r, const std::string& name) const { return r.f[col.at(name)]; }
  double num(const Row& r, const std::string& name) const { return number(at(r, name)).value_or(kNaN); }
};

struct GridAxis {
  std::string key;
  bool log{false};
  bool numeric{true};
  std::vector<std::string> values;  // as results.csv writes them
};

std::string preamble(const std::string& quoted_png, int width, int height) {
  std::ostringstream g;
  g << "set terminal pngcairo size " << width << "," << height << " font 'sans,10' noenhanced\n"
    << "set output " << quoted_png << "\nset grid\nset key top left font ',8'\n";
  return g.str();
}

std::string datablock(const std::string& name, const std::vector<std::vector<double>>& rows) {
  std::string b = "$" + name + " << EOD\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (i) b += ' ';
      b += std::isnan(r[i]) ? std::string("NaN") : format_number(r[i]);
    }
    b += '\n';
  }
  return b + "EOD\n";
}

// metrics.png: one numeric axis x, a curve per series.
std::string line_figure(const Table& t, const GridAxis& x, const std::vector<std::string>& series_of_row,
                        const std::vector<std::string>& series, const std::string& window, double period,
                        const std::string& period_column, bool points_only, const std::string& title,
                        const std::string& quoted_png) {
  static const char* metrics[] = {"rms_error_m", nullptr, "max_error_m", "final_error_m", "peak_tension_n", "peak_thrust_n", "peak_tilt_rad"};
  std::ostringstream g;
  g << preamble(quoted_png, 1600, 800);
  std::vector<std::vector<std::vector<double>>> ok(series.size()), failed(series.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const Row& r = t.rows[i];
    const std::size_t s = static_cast<std::size_t>(std::find(series.begin(), series.end(), series_of_row[i]) - series.begin());
    const double xv = t.num(r, x.key);
    const std::string status = t.at(r, "status");
    if (status == "ok" || status == "saturated") {
      std::vector<double> v = {xv};
      for (const char* m : metrics) v.push_back(t.num(r, m ? m : window));
      ok[s].push_back(v);
    } else {
      const double T = period_column.empty() ? period : t.num(r, period_column);
      const double step = t.num(r, "event_step");
      failed[s].push_back({xv, status == "diverged" ? step * T : 0.0, status == "diverged" ? 1.0 : 0.0});
    }
  }
  for (std::size_t s = 0; s < series.size(); ++s) {
    std::sort(ok[s].begin(), ok[s].end());
    g << datablock("ok" + std::to_string(s), ok[s]) << datablock("failed" + std::to_string(s), failed[s]);
  }
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  for (const auto& v : x.values) x_lo = std::min(x_lo, *number(v)), x_hi = std::max(x_hi, *number(v));
  g << "set multiplot layout 2,4 title " << q(title) << "\n";
  g << "set xlabel " << q(x.key) << "\n" << (x.log ? "set logscale x\n" : "") << "set xrange [" << format_number(x_lo)
    << ":" << format_number(x_hi) << "]\n";
  static const char* labels[] = {"RMS error [m]", nullptr, "max error [m]", "final error [m]", "peak cable tension at the tool [N]",
                                 "peak thrust [N]", "peak tilt [rad]"};  // |beta|; 3-D: the thrust axis from vertical
  const std::string style = points_only ? "with points pt 7 ps 0.5" : "with linespoints pt 7 ps 0.6";
  for (int m = 0; m < 7; ++m) {
    const bool error = m < 4;
    bool positive = true, any = false;
    for (const auto& s : ok)
      for (const auto& v : s) positive = positive && v[1 + m] > 0.0, any = any || std::isfinite(v[1 + m]);
    g << "set title " << q(labels[m] ? labels[m] : window == "rms_error_5_10_m" ? "RMS error 5-10 s [m]" : "RMS error in the window [m]")
      << "\nset ylabel ''\n" << (error && positive ? "set logscale y\n" : "unset logscale y\n");
    // No run has a value here (every run ended before the metrics window): an empty panel that says so.
    if (!any) g << "set yrange [0:1]\nset label 1 " << q(labels[m] ? "no value" : "no step in the window") << " at graph 0.5,0.5 center\n";
    g << "plot ";
    for (std::size_t s = 0; s < series.size(); ++s)
      g << (s ? ", " : "") << "$ok" << s << " using 1:" << (2 + m) << " " << style << " lc " << (s + 1) << " title " << q(series[s]);
    g << "\n";
    if (!any) g << "unset label 1\nset yrange [*:*]\n";
  }
  // No run failed: an empty panel that says so (gnuplot cannot autoscale a plot without a point).
  const bool none_failed = std::all_of(failed.begin(), failed.end(), [](const auto& f) { return f.empty(); });
  g << "unset logscale y\nset title 'failed runs: time of divergence [s] (refused, error: at 0)'\n"
    << (none_failed ? "set yrange [0:1]\nset label 1 'no failed run' at graph 0.5,0.5 center\n" : "set yrange [0:*]\n") << "plot ";
  for (std::size_t s = 0; s < series.size(); ++s)
    g << (s ? ", " : "") << "$failed" << s << " using 1:2 with points pt 2 ps 1.2 lc " << (s + 1) << " title " << q(series[s]);
  g << "\nunset multiplot\n";
  return g.str();
}

// heatmap.png: two numeric axes (indices of their values), RMS error as colour, a panel per series.
std::string heat_figure(const Table& t, GridAxis x, GridAxis y, const std::vector<std::string>& series_of_row,
                        const std::vector<std::string>& series, const std::string& title, const std::string& quoted_png) {
  // Cells in ascending order of each axis, whatever order the sweep lists its values in.
  for (GridAxis* a : {&x, &y})
    std::stable_sort(a->values.begin(), a->values.end(), [](const std::string& l, const std::string& r) { return *number(l) < *number(r); });
  const auto index = [](const GridAxis& a, const std::string& v) {
    return static_cast<double>(std::find(a.values.begin(), a.values.end(), v) - a.values.begin());
  };
  const std::size_t nx = x.values.size(), ny = y.values.size();
  const bool letters = nx <= 24 && ny <= 24;  // a letter per failed cell while the cells are wide enough for one
  std::ostringstream g;
  const int panels = static_cast<int>(series.size());
  g << preamble(quoted_png, 800 * std::min(panels, 2), 600 * ((panels + 1) / 2));
  // Each panel its own colour range (the controllers' errors differ by 20x), log when it spans a decade.
  std::vector<double> lo(series.size(), std::numeric_limits<double>::infinity()), hi(series.size(), 0.0);
  std::vector<bool> positive(series.size(), true);
  for (std::size_t s = 0; s < series.size(); ++s) {
    // cells: the RMS error of the ok and saturated runs; status: an opaque colour over each failed cell.
    std::vector<std::vector<double>> cells(nx * ny), status_cells(nx * ny);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        cells[j * nx + i] = {double(i), double(j), kNaN};
        status_cells[j * nx + i] = {double(i), double(j), 0, 0, 0, 0};
      }
    std::string marks;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      if (series_of_row[i] != series[s]) continue;
      const Row& r = t.rows[i];
      const double xi = index(x, t.at(r, x.key)), yj = index(y, t.at(r, y.key));
      const std::string status = t.at(r, "status");
      const std::size_t c = static_cast<std::size_t>(yj) * nx + static_cast<std::size_t>(xi);
      if (status == "ok" || status == "saturated") {
        cells[c][2] = t.num(r, "rms_error_m");
        positive[s] = positive[s] && cells[c][2] > 0.0;
        lo[s] = std::min(lo[s], cells[c][2]);
        hi[s] = std::max(hi[s], cells[c][2]);
      } else {
        const double grey = status == "diverged" ? 110 : status == "refused" ? 200 : 0;
        status_cells[c] = {xi, yj, status == "error" ? 220.0 : grey, status == "error" ? 40.0 : grey, status == "error" ? 40.0 : grey, 255};
      }
      const char* mark = status == "diverged" ? "D" : status == "refused" ? "R" : status == "error" ? "E" : status == "saturated" ? "s" : nullptr;
      if (mark && letters) marks += format_number(xi) + " " + format_number(yj) + " " + mark + "\n";
    }
    g << datablock("cells" + std::to_string(s), cells) << datablock("status" + std::to_string(s), status_cells) << "$marks"
      << s << " << EOD\n" << marks << "EOD\n";
  }
  const auto tics = [](const GridAxis& a) {
    const std::size_t every = std::max<std::size_t>(1, (a.values.size() + 9) / 10);
    std::string out = "(";
    for (std::size_t i = 0; i < a.values.size(); i += every) {
      const auto v = number(a.values[i]);
      out += (i ? ", " : "") + q(v ? short_number(*v) : a.values[i]) + " " + std::to_string(i);
    }
    return out + ")";
  };
  g << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n"
    << "set format cb '%.3g'\nset cblabel 'RMS error [m]'\nunset key\nunset grid\n"
    << "set xtics " << tics(x) << "\nset ytics " << tics(y) << "\n"
    << "set xrange [-0.5:" << nx - 0.5 << "]\nset yrange [-0.5:" << ny - 0.5 << "]\n"
    << "set xlabel " << q(x.key) << "\nset ylabel " << q(y.key) << "\n"
    << "set multiplot layout " << (panels + 1) / 2 << "," << std::min(panels, 2) << " title "
    << q(title + "  (dark grey: diverged, light grey: refused, red: error" + (letters ? "; s: saturated)" : ")")) << "\n";
  for (std::size_t s = 0; s < series.size(); ++s) {
    if (hi[s] > lo[s]) {
      const bool log = positive[s] && hi[s] > 10 * lo[s];
      g << "set cbrange [" << format_number(lo[s]) << ":" << format_number(hi[s]) << "]\n"
        << (log ? "set logscale cb\n" : "unset logscale cb\nset cbtics auto\n");
      if (log) {  // 1, 2, 5 per decade: gnuplot's own log tics label decades only
        std::string tics;
        for (double d = std::pow(10.0, std::floor(std::log10(lo[s]))); d <= hi[s]; d *= 10)
          for (const double m : {1.0, 2.0, 5.0})
            if (m * d >= lo[s] && m * d <= hi[s]) tics += (tics.empty() ? "" : ", ") + short_number(m * d);
        g << "set cbtics (" << tics << ")\n";
      }
    } else {
      g << "set autoscale cb\nunset logscale cb\nset cbtics auto\n";
    }
    g << "set title " << q(series[s]) << "\nplot $cells" << s << " using 1:2:3 with image, $status" << s
      << " using 1:2:3:4:5:6 with rgbalpha, $marks" << s << " using 1:2:3 with labels font ',9' tc rgb 'white'\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

// mc_rms.png: histogram and empirical CDF of the RMS error, per series.
std::string mc_figure(const Table& t, const std::vector<std::string>& series_of_row, const std::vector<std::string>& series,
                      const std::string& title, const std::string& quoted_png) {
  std::vector<std::vector<double>> values(series.size());
  std::map<std::string, int> failed;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::string status = t.at(t.rows[i], "status");
    const std::size_t s = static_cast<std::size_t>(std::find(series.begin(), series.end(), series_of_row[i]) - series.begin());
    if (status == "ok" || status == "saturated") values[s].push_back(t.num(t.rows[i], "rms_error_m"));
    else ++failed[status];
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (auto& v : values) {
    std::sort(v.begin(), v.end());
    if (!v.empty()) lo = std::min(lo, v.front()), hi = std::max(hi, v.back());
  }
  const bool log_bins = lo > 0.0 && hi / lo > 20.0;
  constexpr int kBins = 60;
  std::ostringstream g;
  g << preamble(quoted_png, 1400, 600);
  for (std::size_t s = 0; s < series.size(); ++s) {
    std::vector<std::vector<double>> hist, cdf;
    if (!values[s].empty() && hi > lo) {
      std::vector<double> count(kBins, 0.0);
      for (const double v : values[s]) {
        const double f = log_bins ? std::log(v / lo) / std::log(hi / lo) : (v - lo) / (hi - lo);
        ++count[std::min(kBins - 1, static_cast<int>(f * kBins))];
      }
      for (int b = 0; b < kBins; ++b) {
        const double f = (b + 0.5) / kBins;
        hist.push_back({log_bins ? lo * std::pow(hi / lo, f) : lo + (hi - lo) * f, count[b]});
      }
    }
    const auto n = static_cast<double>(values[s].size());
    for (std::size_t i = 0; i < values[s].size(); ++i) cdf.push_back({values[s][i], (i + 1) / n});
    g << datablock("hist" + std::to_string(s), hist) << datablock("cdf" + std::to_string(s), cdf);
  }
  std::string failures;
  for (const auto& [status, n] : failed) failures += (failures.empty() ? "" : ", ") + std::to_string(n) + " " + status;
  g << "set multiplot layout 1,2 title " << q(title + (failures.empty() ? "" : "  (not shown: " + failures + ")")) << "\n"
    << "set xlabel 'RMS error [m]'\n" << (log_bins ? "set logscale x\n" : "");
  if (hi > lo)
    g << "set xrange [" << format_number(log_bins ? lo / 1.25 : lo - 0.05 * (hi - lo)) << ":"
      << format_number(log_bins ? hi * 1.25 : hi + 0.05 * (hi - lo)) << "]\n";
  g << "set title 'histogram'\nset ylabel 'runs'\nplot ";
  for (std::size_t s = 0; s < series.size(); ++s)
    g << (s ? ", " : "") << "$hist" << s << " using 1:2 with histeps lw 2 lc " << (s + 1) << " title " << q(series[s]);
  g << "\nset title 'empirical CDF'\nset ylabel 'fraction of runs'\nset yrange [0:1]\nplot ";
  for (std::size_t s = 0; s < series.size(); ++s)
    g << (s ? ", " : "") << "$cdf" << s << " using 1:2 with steps lw 2 lc " << (s + 1) << " title " << q(series[s]);
  g << "\nunset multiplot\n";
  return g.str();
}

}  // namespace

std::vector<FigureScript> figure_scripts(const nlohmann::json& sweep, const ResultsTable& results, double control_period_s,
                                         const std::function<std::string(const std::string&)>& quoted_output,
                                         std::vector<std::string>* notes) {
  std::vector<FigureScript> out;
  const auto note = [&](const std::string& n) {
    if (notes) notes->push_back(n);
  };
  Table t;
  const std::vector<std::string> head = split_csv(results.header);
  for (std::size_t i = 0; i < head.size(); ++i) t.col[head[i]] = i;
  for (const auto& [id, line] : results.rows) t.rows.push_back({split_csv(std::string_view(line).substr(0, line.size() - 1))});
  if (t.rows.empty()) {
    note("no figures: no runs");
    return out;
  }
  const std::string window = head[head.size() - 6];

  std::vector<GridAxis> numeric, categorical;
  std::string period_column;
  for (const auto& a : sweep.at("grid")) {
    GridAxis g;
    g.key = a.at("key");
    g.log = a.at("scale") == "log";
    for (const auto& v : a.at("values")) {
      g.values.push_back(v);
      g.numeric = g.numeric && number(g.values.back()).has_value();
    }
    if (g.key == "control_period_s") period_column = g.key;
    if (g.values.size() < 2) continue;
    (g.numeric && g.key != "tool.controller" ? numeric : categorical).push_back(g);
  }
  const bool mc = sweep.contains("monte_carlo");
  // Series: the categorical axes' values (and the controller, swept or not); for the Monte Carlo figure, every
  // grid point.
  const auto series_of = [&](bool all_axes) {
    std::vector<std::string> of_row, names;
    for (const Row& r : t.rows) {
      std::string s;
      const auto add = [&](const std::string& v) { s += (s.empty() ? "" : ", ") + v; };
      if (all_axes)
        for (const auto& a : numeric) add(a.key + " = " + t.at(r, a.key));
      for (const auto& a : categorical) add(t.at(r, a.key));
      if (t.col.count("tool.controller") && std::none_of(categorical.begin(), categorical.end(), [](const GridAxis& a) { return a.key == "tool.controller"; }))
        add(t.at(r, "tool.controller"));
      of_row.push_back(s);
      if (std::find(names.begin(), names.end(), s) == names.end()) names.push_back(s);
    }
    return std::make_pair(of_row, names);
  };
  const std::string title = sweep.value("name", std::string("sweep"));
  const auto [row_series, series] = series_of(false);
  if (series.size() > kMaxSeries) {
    note("no grid figure: " + std::to_string(series.size()) + " series (at most " + std::to_string(kMaxSeries) + ")");
  } else if (numeric.size() == 1) {
    out.push_back({"metrics.png", line_figure(t, numeric[0], row_series, series, window, control_period_s, period_column, mc,
                                              title, quoted_output("metrics.png"))});
  } else if (numeric.size() == 2 && !mc) {
    out.push_back({"heatmap.png", heat_figure(t, numeric[0], numeric[1], row_series, series, title, quoted_output("heatmap.png"))});
  } else if (numeric.size() == 2) {
    note("no heat map: a grid of two axes with monte_carlo has many runs per cell");
  } else if (numeric.size() > 2) {
    note("no grid figure: " + std::to_string(numeric.size()) + " numeric axes (a figure shows one or two)");
  }
  if (mc) {
    const auto [mc_row_series, mc_series] = series_of(true);
    if (mc_series.size() > kMaxSeries)
      note("no Monte Carlo figure: " + std::to_string(mc_series.size()) + " grid points (at most " + std::to_string(kMaxSeries) + ")");
    else
      out.push_back({"mc_rms.png", mc_figure(t, mc_row_series, mc_series, title, quoted_output("mc_rms.png"))});
  }
  return out;
}

}  // namespace tandem::sweep
