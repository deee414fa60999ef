#ifndef LT3B_VALIDATION_PLOT_H_
#define LT3B_VALIDATION_PLOT_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cr3bp/case.h"
#include "cr3bp/halo.h"
#include "cr3bp/trajectory.h"

namespace lt3b::validation {

// One solution to draw; the label is its legend entry.
struct PlotSeries {
  std::string label;
  cr3bp::Trajectory trajectory;
  // Where the series touches the altitude bound (an extremal's touches), marked on the
  // trajectory and altitude figures.
  std::vector<cr3bp::TrajectorySample> touches;
};

// The samples of trajectory at the given times (the re-integration of an extremal has one at each
// touch), for PlotSeries::touches.
std::vector<cr3bp::TrajectorySample> SamplesAt(const cr3bp::Trajectory& trajectory,
                                               const std::vector<double>& times);

struct PlotOptions {
  // The gnuplot program, looked up on PATH when it has no slash. png and svg choose the formats.
  std::string gnuplot = "gnuplot";
  bool png = true;
  bool svg = true;
};

// The target's halo on the trajectory figures (x-y and 3-D): the orbit over one period and, for a
// free arrival phase, the arrival point; the case's target is then labelled the fixed point.
struct HaloDrawing {
  std::vector<cr3bp::Vector6> orbit;  // synodic states
  std::optional<cr3bp::Vector6> arrival;
};
// The orbit at `samples` phases evenly spread over its period (HaloOrbit::StateAt); phases whose
// propagation fails are left out.
HaloDrawing DrawHalo(const cr3bp::HaloOrbit& orbit,
                     const std::optional<cr3bp::Vector6>& arrival,
                     int samples = 240);

struct PlotResult {
  bool gnuplot_found = false;
  std::vector<std::string> files;  // every file written, data and scripts included
  std::string message;
};

// The paper's figures 3-11 for every series overlaid, in the Earth-centred rotating frame (ECRF,
// x_E = x + mu): trajectory_xy (Earth and Moon at true size, L1, the target), trajectory_3d,
// thrust (the thrust acceleration Tmax/m along the ECRF radial, transverse and z axes, mm/s^2),
// mass (the mass fraction) and altitude (over the Earth, km, log scale, with the case's bound and
// the touches), against time in TU; each as .png and/or .svg in out_dir, beside
// the gnuplot data (plots.dat, long trajectories thinned) and script (plots.gp). Images appear
// only whole: gnuplot writes temporary names that are renamed once it has exited with 0.
// Without gnuplot nothing is written and the result says "gnuplot not found: plots skipped"; a
// gnuplot that fails leaves no image and its output in message. Throws InputError only when
// out_dir or a file in it cannot be written. Series without samples are left out. With halo, the
// trajectory figures draw it too (its samples in halo.dat).
PlotResult PlotSolutions(const cr3bp::Case& c,
                         const std::vector<PlotSeries>& series,
                         const std::string& out_dir,
                         const PlotOptions& options = {},
                         const HaloDrawing* halo = nullptr);

// The pieces PlotSolutions is made of, for other figures (sweep/collect.h's trade plots).

// A gnuplot single-quoted string.
std::string GnuplotQuoted(const std::string& s);

// The image formats options ask for, as {extension, gnuplot terminal}.
std::vector<std::pair<std::string, std::string>> ImageTerminals(const PlotOptions& options);

// A script to run in a directory, the files it reads and the images it writes (each under the
// name NAME.tmp, which RunGnuplot renames to NAME once gnuplot has exited with 0).
struct GnuplotJob {
  std::vector<std::pair<std::string, std::string>> files;  // {name, content}, the script included
  std::string script_file;                                 // the one of files gnuplot runs
  std::vector<std::string> images;
};
// Finds gnuplot (options.gnuplot), writes the files into out_dir atomically and runs the script
// there; the result as PlotSolutions describes it (nothing is written without gnuplot).
PlotResult RunGnuplot(const GnuplotJob& job,
                      const std::string& out_dir,
                      const PlotOptions& options = {});

}  // namespace lt3b::validation

#endif  // LT3B_VALIDATION_PLOT_H_
