#include "tandem/io/plot.hpp"

#include <cerrno>
#include <cstring>
#include <iterator>
#include <map>
#include <fcntl.h>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "tandem/io/out_file.hpp"

extern char** environ;  // posix_spawnp passes the environment on

namespace tandem::io {

namespace {

/// Runs argv (no shell: the arguments reach the program as they are), its stdout and stderr into *output.
/// Returns the exit status, or -1 with *output saying why it could not run or was killed.
int run_program(const std::vector<std::string>& args, std::string* output) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    *output = std::string("pipe: ") + std::strerror(errno);
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    *output = "cannot start " + args[0] + ": " + std::strerror(rc);
    return -1;
  }
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    output->append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      *output += std::string("waitpid: ") + std::strerror(errno);
      return -1;
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  *output += args[0] + " was killed by signal " + std::to_string(WTERMSIG(status));
  return -1;
}

}  // namespace

bool gnuplot_quoted(const std::filesystem::path& p, std::string* out, std::string* why) {
  const std::string s = p.string();
  if (s.find_first_of("\n\r") != std::string::npos) {
    if (why) *why = "the path '" + s + "' holds a line break, which a gnuplot script cannot quote";
    return false;
  }
  out->assign(1, '\'');
  for (const char c : s) {
    out->push_back(c);
    if (c == '\'') out->push_back('\'');
  }
  out->push_back('\'');
  return true;
}

bool run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& png, std::string* why) {
  std::error_code ec;
  std::filesystem::remove(png, ec);  // so that a figure gnuplot could not write is not mistaken for this one
  std::string out;
  const int rc = run_program({"gnuplot", script.string()}, &out);
  if (rc != 0) {
    if (why) *why = rc < 0 ? out + " (is gnuplot installed?)" : "gnuplot failed (exit status " + std::to_string(rc) + "): " + out;
    return false;
  }
  if (std::filesystem::file_size(png, ec) == 0 || ec) {
    if (why) *why = "gnuplot wrote no '" + png.string() + "'" + (out.empty() ? std::string() : ": " + out);
    return false;
  }
  return true;
}

std::string tracking_plot_script(const std::string& quoted_png, const std::map<std::string, std::string>& quoted_csv) {
  // Columns by their header name, never by number: a column added to tool.csv (anywhere) leaves the figure as it is.
  const auto col = [](const char* x, const char* y) {
    return std::string("using (column('") + x + "')):(column('" + y + "'))";
  };
  std::ostringstream g;
  const std::string& first = quoted_csv.begin()->second;
  g << "set terminal pngcairo size 1400,900 font 'sans,10'\n"
    << "set output " << quoted_png << "\n"
    << "set datafile separator ','\nset datafile columnheaders\nset key autotitle columnhead\nset grid\n"
    << "set multiplot layout 2,2 title 'Tool UAV tracking'\n"
    << "set xlabel 't [s]'\nset ylabel 'x [m]'\nset title '(a) x tracking'\n"
    << "plot " << first << " " << col("t_s", "xd_m") << " with lines lw 2 dt 2 lc 'black' title 'desired'";
  for (const auto& [name, q] : quoted_csv)
    g << ", " << q << " " << col("t_s", "x_m") << " with lines lw 1.5 title '" << name << "'";
  g << "\nset ylabel 'y [m]'\nset title '(a) y tracking'\n"
    << "plot " << first << " " << col("t_s", "yd_m") << " with lines lw 2 dt 2 lc 'black' title 'desired'";
  for (const auto& [name, q] : quoted_csv)
    g << ", " << q << " " << col("t_s", "y_m") << " with lines lw 1.5 title '" << name << "'";
  int panel = 0;
  for (const auto& [name, q] : quoted_csv) {
    if (panel++ == 2) break;
    g << "\nset ylabel 'error [m]'\nset title '(" << (panel == 1 ? 'b' : 'c') << ") " << name
      << " tracking error'\n"
      << "plot " << q << " " << col("t_s", "ex_m") << " with lines title 'e_x', '' " << col("t_s", "ey_m")
      << " with lines title 'e_y'";
  }
  g << "\nunset multiplot\n";
  return g.str();
}

namespace {
// Quotes the figure and each run's tool.csv, writes tracking.gp beside the figure from script(png, csvs) and
// runs gnuplot on it.
template <class Script>
bool write_plot(const std::filesystem::path& png, const std::map<std::string, std::filesystem::path>& runs,
                std::string* why, const Script& script_of) {
  if (runs.empty()) {
    if (why) *why = "no runs to plot";
    return false;
  }
  const std::filesystem::path script = png.parent_path() / "tracking.gp";
  std::map<std::string, std::string> csv;  // controller -> its quoted tool.csv
  std::string q_png;
  if (!gnuplot_quoted(png, &q_png, why)) return false;
  for (const auto& [name, dir] : runs)
    if (!gnuplot_quoted(dir / "tool.csv", &csv[name], why)) return false;
  write_file_atomically(script, script_of(q_png, csv));
  return run_gnuplot(script, png, why);
}
}  // namespace

bool write_tracking_plot(const std::filesystem::path& png, const std::map<std::string, std::filesystem::path>& runs,
                         std::string* why) {
  return write_plot(png, runs, why, tracking_plot_script);
}

std::string tracking_plot_script3(const std::string& quoted_png, const std::map<std::string, std::string>& quoted_csv,
                                  const std::vector<std::vector<core::Vec3>>& cable_snapshots) {
  const auto col = [](const char* x, const char* y) {
    return std::string("using (column('") + x + "')):(column('" + y + "'))";
  };
  std::ostringstream g;
  g.precision(17);
  // The cable's nodes at a few instants, inline (one block per instant): no file beside the figure.
  // Comma-separated after a header line, as the CSV files are read (datafile separator and columnheaders).
  g << "$cable << EOD\nx_m,y_m,z_m\n";
  for (const auto& nodes : cable_snapshots) {
    for (const core::Vec3& q : nodes) g << q.x() << ',' << q.y() << ',' << q.z() << '\n';
    g << "\n\n";
  }
  g << "EOD\n";
  const std::string& first = quoted_csv.begin()->second;
  g << "set terminal pngcairo size 1400,1300 font 'sans,10'\n"
    << "set output " << quoted_png << "\n"
    << "set datafile separator ','\nset datafile columnheaders\nset key autotitle columnhead\nset grid\n"
    << "set multiplot layout 3,2 title 'Tool UAV tracking in 3-D (x, y horizontal, z up)'\n";
  // Each run keeps one colour in every panel (the Okabe-Ito palette, in the runs' order).
  const char* palette[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9"};
  std::map<std::string, std::string> colour;
  for (const auto& [name, q] : quoted_csv) colour[name] = palette[colour.size() % std::size(palette)];
  const char* axes[][3] = {{"x", "xd_m", "x_m"}, {"y", "yd_m", "y_m"}, {"z", "zd_m", "z_m"}};
  char panel = 'a';
  for (const auto& a : axes) {
    g << "set xlabel 't [s]'\nset ylabel '" << a[0] << " [m]'\nset title '(" << panel++ << ") " << a[0]
      << " tracking'\nplot " << first << " " << col("t_s", a[1])
      << " with lines lw 2 dt 2 lc 'black' title 'desired'";
    for (const auto& [name, q] : quoted_csv)
      g << ", " << q << " " << col("t_s", a[2]) << " with lines lw 1.5 lc '" << colour[name] << "' title '" << name << "'";
    g << "\n";
  }
  g << "set ylabel '|e| [m]'\nset title '(" << panel++ << ") tracking error norm'\nset logscale y\nset yrange [1e-5:*]\nset format y '%g'\nplot ";
  bool comma = false;
  for (const auto& [name, q] : quoted_csv) {
    g << (comma ? ", " : "") << q << " " << col("t_s", "error_m") << " with lines lc '" << colour[name] << "' title '"
      << name << "'";
    comma = true;
  }
  g << "\nunset logscale y\nset autoscale y\nset format y\n";
  // Two views of the path: from above (x-y) and from the side (x-z), the cable drawn at the instants above.
  // Their keys beside the frame: inside, it would cover the path wherever the scenario takes it.
  const char* views[][4] = {{"y", "yd_m", "y_m", "2"}, {"z", "zd_m", "z_m", "3"}};
  g << "set key outside right top vertical\n";
  for (const auto& v : views) {
    g << "set xlabel 'x [m]'\nset ylabel '" << v[0] << " [m]'\nset size ratio -1\nset title '(" << panel++ << ") "
      << (v[0][0] == 'y' ? "top view (x-y)" : "side view (x-z)") << ", cable at "
      << cable_snapshots.size() << " instants'\n"
      << "plot $cable using 1:" << v[3] << " with linespoints pt 7 ps 0.4 lc 'gray50' title 'cable', " << first
      << " " << col("xd_m", v[1]) << " with lines lw 2 dt 2 lc 'black' title 'desired'";
    for (const auto& [name, q] : quoted_csv)
      g << ", " << q << " " << col("x_m", v[2]) << " with lines lw 1.5 lc '" << colour[name] << "' title '" << name
        << "'";
    g << "\nset size noratio\n";
  }
  g << "set key inside\nunset multiplot\n";
  return g.str();
}

bool write_tracking_plot3(const std::filesystem::path& png, const std::map<std::string, std::filesystem::path>& runs,
                          const std::vector<std::vector<core::Vec3>>& cable_snapshots, std::string* why) {
  return write_plot(png, runs, why, [&](const std::string& q_png, const std::map<std::string, std::string>& csv) {
    return tracking_plot_script3(q_png, csv, cable_snapshots);
  });
}

}  // namespace tandem::io
