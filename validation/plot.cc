#include "validation/plot.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string_view>

#include "cr3bp/dynamics.h"
#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/lagrange.h"
#include "cr3bp/state.h"
#include "cr3bp/units.h"

namespace lt3b::validation {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDataFile = "plots.dat";
constexpr const char* kHaloFile = "halo.dat";
constexpr const char* kScriptFile = "plots.gp";

// Thinning of long trajectories: a sample is kept once the Earth-centred polar angle has turned
// by kKeepAngle or the time advanced by kKeepTimeFraction of the arc since the last kept one, and
// at every perigee. The angle rule keeps the fast perigee passes dense (up to 360 points per
// revolution), the time rule the slow apogee arcs and the thrust histories; perigees themselves
// are kept so that the thinned curve shows the true closest approach.
constexpr double kKeepAngle = 1.0 * std::numbers::pi / 180.0;
constexpr double kKeepTimeFraction = 1.0 / 1000.0;

struct Figure {
  const char* name;   // file name without extension
  int width, height;  // pixels of the PNG, points of the SVG
  std::string commands;
};

// The absolute path of program (searched on PATH when it has no slash), or "" if there is no
// executable file of that name.
std::string FindProgram(const std::string& program) {
  auto executable = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (program.empty()) return "";
  if (program.find('/') != std::string::npos) {
    return executable(program) ? fs::absolute(program).string() : "";
  }
  const char* path = std::getenv("PATH");
  std::string_view dirs = path ? path : "";
  while (true) {
    const std::size_t colon = dirs.find(':');
    const std::string_view dir = dirs.substr(0, colon);
    const fs::path candidate = fs::path(dir.empty() ? "." : std::string(dir)) / program;
    if (executable(candidate)) return fs::absolute(candidate).string();
    if (colon == std::string_view::npos) return "";
    dirs.remove_prefix(colon + 1);
  }
}

std::string ShellQuoted(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

// One gnuplot plot or splot command from its terms.
std::string PlotCommand(const char* command, const std::vector<std::string>& terms) {
  std::string out = command;
  for (std::size_t i = 0; i < terms.size(); ++i) out += (i ? ", " : " ") + terms[i];
  return out + "\n";
}

// Indices of the samples to draw (see kKeepAngle).
std::vector<std::size_t> ThinnedSamples(const cr3bp::Trajectory& trajectory, double mu) {
  const std::vector<cr3bp::TrajectorySample>& s = trajectory.samples;
  const double keep_dt = kKeepTimeFraction * (s.back().t - s.front().t);
  auto earth_distance = [&](std::size_t i) {
    return cr3bp::EarthDistance(s[i].state.head<3>(), mu);
  };
  auto polar_angle = [&](std::size_t i) { return std::atan2(s[i].state[1], s[i].state[0] + mu); };
  std::vector<std::size_t> kept = {0};
  double kept_angle = polar_angle(0);
  double angle = kept_angle;
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    angle = cr3bp::UnwrapNear(polar_angle(i), angle);
    const double d = earth_distance(i);
    const bool perigee = d < earth_distance(i - 1) && d <= earth_distance(i + 1);
    if (perigee || std::abs(angle - kept_angle) >= kKeepAngle ||
        s[i].t - s[kept.back()].t >= keep_dt) {
      kept.push_back(i);
      kept_angle = angle;
    }
  }
  if (s.size() > 1) kept.push_back(s.size() - 1);
  return kept;
}

// One block per series (gnuplot's "index"): t [TU], ECRF x, y, z [LU], thrust acceleration along
// the ECRF radial, transverse and z axes [mm/s^2], mass fraction.
std::string DataFile(const cr3bp::Case& c, const std::vector<const PlotSeries*>& series) {
  const cr3bp::Engine engine = c.engine();
  const double to_mm_s2 = 1e3 * c.units.AccelerationUnitMps2();
  std::string out =
      "# lt3b plot data, case " + c.name +
      ": t [TU], x_E y z [LU] (Earth-centred rotating frame), a_r a_theta a_z [mm/s^2], m, "
      "altitude over the Earth [km]\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const cr3bp::Trajectory& trajectory = series[k]->trajectory;
    if (k > 0) out += "\n\n";  // gnuplot's index separator
    out += "# index " + std::to_string(k) + ": " + series[k]->label + "\n";
    for (std::size_t i : ThinnedSamples(trajectory, c.mu)) {
      const cr3bp::TrajectorySample& p = trajectory.samples[i];
      const double xe = p.state[0] + c.mu;
      const double theta = std::atan2(p.state[1], xe);
      const cr3bp::Vector3 a = (engine.tmax / p.mass * to_mm_s2) * p.thrust;
      const double altitude_km =
          cr3bp::EarthDistance(p.state.head<3>(), c.mu) * c.units.lu_km - cr3bp::kEarthRadiusKm;
      out += Format("%.9g %.9g %.9g %.9g %.6g %.6g %.6g %.9g %.9g\n",
                    p.t,
                    xe,
                    p.state[1],
                    p.state[2],
                    a.dot(cr3bp::RadialAxis(theta)),
                    a.dot(cr3bp::TransverseAxis(theta)),
                    a[2],
                    p.mass,
                    altitude_km);
    }
  }
  return out;
}

// The four figures of the paper's 3-11 (METHOD.md §4), each drawing every series in its own
// colour (linetype k + 1) so that one solution has one colour throughout.
std::vector<Figure> Figures(const cr3bp::Case& c,
                            const std::vector<const PlotSeries*>& series,
                            const HaloDrawing* halo) {
  const double earth_radius = cr3bp::kEarthRadiusKm / c.units.lu_km;
  const double moon_radius = cr3bp::kMoonRadiusKm / c.units.lu_km;
  const double l1 = cr3bp::LagrangeL1(c.mu) + c.mu;
  const cr3bp::Vector3 target(c.target[0] + c.mu, c.target[1], c.target[2]);
  const std::string data = GnuplotQuoted(kDataFile);
  auto curves = [&](const char* columns) {
    std::vector<std::string> terms;
    for (std::size_t k = 0; k < series.size(); ++k) {
      terms.push_back(Format("%s index %zu using %s with lines lt %zu lw 1.5 title %s noenhanced",
                             data.c_str(),
                             k,
                             columns,
                             k + 1,
                             GnuplotQuoted(series[k]->label).c_str()));
    }
    return terms;
  };
  auto with = [](std::vector<std::string> terms, const std::vector<std::string>& more) {
    terms.insert(terms.end(), more.begin(), more.end());
    return terms;
  };
  // A marker is one point of gnuplot's '+' pseudo-file at the given coordinates.
  auto marker = [](const std::string& using_columns, const std::string& style) {
    return "'+' using " + using_columns + " every ::0::0 with " + style;
  };
  const std::string title = GnuplotQuoted("lt3b case " + c.name) + " noenhanced";
  const std::string common = "set grid\n";
  const std::string time_axis =
      Format("set xlabel 'time [TU]   (1 TU = %.4f days)'\n", c.units.TimeUnitDays());
  const std::string l1_style = "points pt 2 ps 2 lw 2 lc rgb 'black' title 'L1'";
  const bool free_phase = halo != nullptr && halo->arrival.has_value();
  const std::string target_style = Format("points pt 7 ps 1.5 lc rgb 'red' title '%s'",
                                          free_phase ? "target (fixed point)" : "target");
  // The halo as a line and the free phase's arrival as a marker, in one colour.
  std::vector<std::string> halo_xy, halo_3d;
  if (halo != nullptr && !halo->orbit.empty()) {
    const std::string file = GnuplotQuoted(kHaloFile);
    const std::string line = "with lines lw 1 lc rgb '#e66101' title 'halo orbit'";
    halo_xy.push_back(file + " using 1:2 " + line);
    halo_3d.push_back(file + " using 1:2:3 " + line);
    if (free_phase) {
      const cr3bp::Vector6& a = *halo->arrival;
      const std::string style = "points pt 5 ps 1.5 lc rgb '#e66101' title 'arrival (phase free)'";
      halo_xy.push_back(marker(Format("(%.9g):(%.9g)", a[0] + c.mu, a[1]), style));
      halo_3d.push_back(marker(Format("(%.9g):(%.9g):(%.9g)", a[0] + c.mu, a[1], a[2]), style));
    }
  }

  // The touches of every series, in its colour: on the trajectory at (x_E, y), on the altitude
  // figure at (t, altitude).
  std::vector<std::string> touches_xy, touches_altitude;
  for (std::size_t k = 0; k < series.size(); ++k) {
    for (std::size_t i = 0; i < series[k]->touches.size(); ++i) {
      const cr3bp::TrajectorySample& p = series[k]->touches[i];
      const std::string key =
          i == 0 ? "title " + GnuplotQuoted(series[k]->label + ": touches of the bound") +
                       " noenhanced"
                 : std::string("notitle");
      const std::string style = Format("points pt 9 ps 2 lc %zu ", k + 1) + key;
      touches_xy.push_back(marker(Format("(%.9g):(%.9g)", p.state[0] + c.mu, p.state[1]), style));
      const double altitude_km =
          cr3bp::EarthDistance(p.state.head<3>(), c.mu) * c.units.lu_km - cr3bp::kEarthRadiusKm;
      touches_altitude.push_back(marker(Format("(%.9g):(%.9g)", p.t, altitude_km), style));
    }
  }
  std::vector<Figure> figures;
  figures.push_back(
      {"trajectory_xy",
       1200,
       700,
       "set title " + title + "\n" + common +
           "set key below box\nset size ratio -1\nset xlabel 'x_E [LU]'\nset ylabel 'y [LU]'\n" +
           Format("set label 'L1' at %.9g,0 offset 0.6,0.8 front\n", l1) +
           Format("set label 'target' at %.9g,%.9g offset 0.6,-0.8 front\n", target[0], target[1]) +
           PlotCommand(
               "plot",
               with(with(curves("2:3"),
                         {marker(Format("(0):(0):(%.9g)", earth_radius),
                                 "circles fs solid 0.8 lc rgb '#2a6fbf' title 'Earth (true size)'"),
                          marker(Format("(1):(0):(%.9g)", moon_radius),
                                 "circles fs solid 0.8 lc rgb '#777777' title 'Moon (true size)'"),
                          // The Moon is 4 pixels wide at this scale: a ring shows where it is.
                          marker("(1):(0)", "points pt 6 ps 1.5 lc rgb '#777777' notitle"),
                          marker(Format("(%.9g):(0)", l1), l1_style),
                          marker(Format("(%.9g):(%.9g)", target[0], target[1]), target_style)}),
                    with(touches_xy, halo_xy)))});
  figures.push_back(
      {"trajectory_3d",
       1100,
       850,
       "set title " + title + "\n" + common +
           "set key top left box opaque\nset view 60,30\nset xyplane at 0\n"
           "set xlabel 'x_E [LU]'\nset ylabel 'y [LU]'\nset zlabel 'z [LU]' rotate parallel\n" +
           PlotCommand(
               "splot",
               with(
                   with(curves("2:3:4"),
                        {marker("(0):(0):(0)", "points pt 7 ps 2.5 lc rgb '#2a6fbf' title 'Earth'"),
                         marker("(1):(0):(0)", "points pt 7 ps 1.5 lc rgb '#777777' title 'Moon'"),
                         marker(Format("(%.9g):(0):(0)", l1), l1_style),
                         marker(Format("(%.9g):(%.9g):(%.9g)", target[0], target[1], target[2]),
                                target_style)}),
                   halo_3d))});
  figures.push_back({"thrust",
                     1100,
                     950,
                     // Fixed margins keep the three panels' time axes aligned; the one key
                     // sits below them all.
                     "set multiplot layout 3,1 margins 0.09,0.97,0.15,0.93 spacing 0,0.08 title " +
                         title + "\n" + common + time_axis + "unset key\n" +
                         "set ylabel 'a_r [mm/s^2]'\n" + PlotCommand("plot", curves("1:5")) +
                         "set ylabel 'a_{\u03b8} [mm/s^2]'\n" + PlotCommand("plot", curves("1:6")) +
                         "set key at screen 0.5,0.01 center bottom box\n"
                         "set ylabel 'a_z [mm/s^2]'\n" +
                         PlotCommand("plot", curves("1:7")) + "unset multiplot\n"});
  figures.push_back({"mass",
                     1100,
                     600,
                     "set title " + title + "\n" + common + time_axis +
                         "set key top right box opaque\nset ylabel 'mass fraction m'\n" +
                         PlotCommand("plot", curves("1:8"))});
  // Altitudes below 1 km (a path through the Earth, without the bound) have no place on the log
  // scale and are left out.
  std::vector<std::string> bound;
  if (c.approx.min_altitude_km && *c.approx.min_altitude_km >= 1.0) {
    bound.push_back(
        Format("%.9g with lines dt 2 lw 2 lc rgb 'black' title %s",
               *c.approx.min_altitude_km,
               GnuplotQuoted(Format("bound, %g km", *c.approx.min_altitude_km)).c_str()));
  }
  figures.push_back(
      {"altitude",
       1100,
       600,
       "set title " + title + "\n" + common + time_axis +
           "set key top left box opaque\nset logscale y\n"
           "set ylabel 'altitude over the Earth [km]'\n" +
           PlotCommand("plot",
                       with(with(curves("1:($9 >= 1 ? $9 : 1/0)"), bound), touches_altitude))});
  return figures;
}

std::string TempName(const std::string& file) { return file + ".tmp"; }

}  // namespace

HaloDrawing DrawHalo(const cr3bp::HaloOrbit& orbit,
                     const std::optional<cr3bp::Vector6>& arrival,
                     int samples) {
  HaloDrawing out;
  out.arrival = arrival;
  for (int i = 0; i <= samples; ++i) {
    const std::optional<cr3bp::Vector6> x = orbit.StateAt(orbit.period() * i / samples);
    if (x) out.orbit.push_back(*x);
  }
  return out;
}

std::vector<cr3bp::TrajectorySample> SamplesAt(const cr3bp::Trajectory& trajectory,
                                               const std::vector<double>& times) {
  std::vector<cr3bp::TrajectorySample> out;
  for (double t : times) {
    const auto at = std::min_element(
        trajectory.samples.begin(), trajectory.samples.end(), [t](const auto& a, const auto& b) {
          return std::abs(a.t - t) < std::abs(b.t - t);
        });
    if (at != trajectory.samples.end()) out.push_back(*at);
  }
  return out;
}

// A gnuplot single-quoted string: only the quote itself needs escaping, by doubling.
std::string GnuplotQuoted(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("''") : std::string(1, ch);
  return out + "'";
}

std::vector<std::pair<std::string, std::string>> ImageTerminals(const PlotOptions& options) {
  std::vector<std::pair<std::string, std::string>> formats;
  if (options.png) formats.emplace_back("png", "pngcairo enhanced font 'Sans,12'");
  if (options.svg) formats.emplace_back("svg", "svg enhanced font 'Sans,12' background '#ffffff'");
  return formats;
}

PlotResult PlotSolutions(const cr3bp::Case& c,
                         const std::vector<PlotSeries>& series,
                         const std::string& out_dir,
                         const PlotOptions& options,
                         const HaloDrawing* halo) {
  PlotResult result;
  std::vector<const PlotSeries*> drawn;
  for (const PlotSeries& s : series) {
    if (!s.trajectory.empty()) drawn.push_back(&s);
  }
  result.gnuplot_found = !FindProgram(options.gnuplot).empty();
  if (!result.gnuplot_found) {
    result.message = "gnuplot not found: plots skipped";
    return result;
  }
  if (drawn.empty()) {
    result.message = "no trajectory samples: plots skipped";
    return result;
  }
  std::string script = "# lt3b plots of case " + c.name + ", run in this directory as gnuplot " +
                       kScriptFile + ". Each image is written as NAME.tmp, which lt3b renames\n" +
                       "# once gnuplot has succeeded.\nset encoding utf8\n";
  GnuplotJob job;
  for (const Figure& figure : Figures(c, drawn, halo)) {
    for (const auto& [extension, terminal] : ImageTerminals(options)) {
      const std::string file = std::string(figure.name) + "." + extension;
      job.images.push_back(file);
      script += "\nreset\nset terminal " + terminal +
                Format(" size %d,%d", figure.width, figure.height) + "\nset output " +
                GnuplotQuoted(TempName(file)) + "\n" + figure.commands + "unset output\n";
    }
  }
  job.files = {{kDataFile, DataFile(c, drawn)}, {kScriptFile, script}};
  if (halo != nullptr && !halo->orbit.empty()) {
    std::string text = "# the halo orbit: x_E = x + mu, y, z (LU), one period\n";
    for (const cr3bp::Vector6& x : halo->orbit) {
      text += Format("%.9g %.9g %.9g\n", x[0] + c.mu, x[1], x[2]);
    }
    job.files.emplace_back(kHaloFile, text);
  }
  job.script_file = kScriptFile;
  return RunGnuplot(job, out_dir, options);
}

PlotResult RunGnuplot(const GnuplotJob& job,
                      const std::string& out_dir,
                      const PlotOptions& options) {
  PlotResult result;
  const std::string gnuplot = FindProgram(options.gnuplot);
  result.gnuplot_found = !gnuplot.empty();
  if (!result.gnuplot_found) {
    result.message = "gnuplot not found: plots skipped";
    return result;
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir + ": cannot create the plot directory: " + ec.message());
  const fs::path dir(out_dir);
  auto in_dir = [&](const std::string& file) { return (dir / file).string(); };
  for (const auto& [name, content] : job.files) {
    WriteFileAtomically(in_dir(name), content);
    result.files.push_back(in_dir(name));
  }
  const std::vector<std::string>& images = job.images;

  // gnuplot writes each image under a temporary name; only a run that succeeded renames them.
  const std::string command = "cd -- " + ShellQuoted(out_dir) + " && " + ShellQuoted(gnuplot) +
                              " " + ShellQuoted(job.script_file) + " 2>&1";
  std::string output;
  int status = -1;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
      output.append(buffer, n);
    }
    status = ::pclose(pipe);
  }
  const bool succeeded = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::size_t written = 0;
  for (const std::string& file : images) {
    const fs::path temp = dir / TempName(file);
    if (succeeded && fs::is_regular_file(temp, ec) && fs::file_size(temp, ec) > 0) {
      fs::rename(temp, dir / file, ec);
      if (!ec) {
        result.files.push_back(in_dir(file));
        ++written;
      }
    } else {
      fs::remove(temp, ec);
    }
  }
  if (!succeeded) {
    // gnuplot reports every line of an error; the last few say what went wrong.
    constexpr std::size_t kOutputShown = 2000;
    if (output.size() > kOutputShown) output = "..." + output.substr(output.size() - kOutputShown);
    while (!output.empty() && output.back() == '\n') output.pop_back();
    const std::string how = status == -1 ? std::string("could not be started")
                            : WIFEXITED(status)
                                ? "exited with " + std::to_string(WEXITSTATUS(status))
                                : std::string("was killed");
    result.message = gnuplot + " " + how + ": plots not written in " + out_dir + "\n" + output;
  } else if (written < images.size()) {
    result.message =
        Format("gnuplot wrote %zu of %zu images in %s", written, images.size(), out_dir.c_str());
  } else {
    result.message = Format("%zu plots in %s", written, out_dir.c_str());
  }
  return result;
}

}  // namespace lt3b::validation
