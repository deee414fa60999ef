// lt3b fuel: the minimum-fuel transfer at a fixed tf by homotopy from a minimum-time extremal
// (issue 18; shooting/README.md, "Minimum fuel").

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/options.h"
#include "app/stages.h"
#include "cr3bp/file_io.h"
#include "cr3bp/format.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"
#include "shooting/fuel_shooting.h"
#include "shooting/solution_io.h"

namespace lt3b::app {
namespace {

using json_io::Json;

constexpr double kDaysPerTu = 1.0 / 86400.0;

struct Arc {
  bool on = false;
  double t0 = 0.0;
  double t1 = 0.0;
};

std::vector<Arc> Arcs(const shooting::FuelSolution& s) {
  std::vector<Arc> arcs;
  const auto& sw = s.reintegration.switches;
  // The first arc's throttle is the opposite of what the first switch turns it to.
  bool on = sw.empty() ? s.reintegration.m_final < 1.0 : !sw.front().to_on;
  double t = 0.0;
  for (const indirect::FuelSwitch& w : sw) {
    arcs.push_back({on, t, w.t});
    on = w.to_on;
    t = w.t;
  }
  arcs.push_back({on, t, s.tf});
  return arcs;
}

Json FuelJson(const shooting::FuelSolution& s,
              const shooting::FuelSummary& summary,
              const cr3bp::Case& c,
              const std::string& source) {
  Json j = json_io::SolutionHeader("fuel", c);
  j["description"] =
      "Minimum-fuel extremal at fixed tf (issue 18; shooting/README.md, Minimum fuel). lambda0 = "
      "[lr_x, lr_y, lr_z, lv_x, lv_y, lv_z, lm] at t = 0, synodic, cost multiplier 1, m(0) = 1. "
      "Switching function S = 1 - c |lv| / m - lm; throttle u = 1 where S < 0, u = 0 where S > 0 "
      "(eps = 0), u = clamp((eps - S) / (2 eps), 0, 1) for eps > 0; thrust direction -lv/|lv|; "
      "r' = v, v' = g + h + (u tmax/m) alpha, m' = -u tmax/c, lr' = -G lv, lv' = -lr - Hv^T lv, "
      "lm' = -u tmax |lv| / m^2. Boundary conditions: r(tf), v(tf) = target, lm(tf) = 0. "
      "reintegration: the extremal integrated again from lambda0 with the sign rule at a tighter "
      "tolerance, switches located as events; converged means pos_err, vel_err, |lm_tf| <= 1e-8.";
  j["source"] = source;
  j["converged"] = s.converged;
  j["status"] = std::string(shooting::ToString(summary.termination));
  j["message"] = summary.message;
  j["tf"] = s.tf;
  j["tf_days"] = s.tf * c.units.tu_s * kDaysPerTu;
  j["tf_ratio"] = s.family_tf_min > 0.0 ? s.tf / s.family_tf_min : 0.0;
  j["family_tf_min"] = s.family_tf_min;
  j["eps"] = s.eps;
  j["lambda0"] = std::vector<double>(s.lambda0.data(), s.lambda0.data() + 7);
  Json switches = Json::array();
  for (const indirect::FuelSwitch& w : s.reintegration.switches) {
    switches.push_back({{"t", w.t}, {"to", w.to_on ? "on" : "off"}, {"S", w.s}});
  }
  j["switches"] = switches;
  const double m_p = 1.0 - s.reintegration.m_final;
  j["m_p"] = m_p;
  j["m_final_kg"] = s.reintegration.m_final * c.spacecraft.mass_kg;
  j["min_time_m_p"] = c.engine().MassFlow() * s.family_tf_min;
  j["n_rev"] = s.reintegration.n_rev;
  j["reintegration"] = {{"pos_err", s.reintegration.pos_err},
                        {"vel_err", s.reintegration.vel_err},
                        {"lm_tf", s.reintegration.lm_tf},
                        {"max_switch_S", s.reintegration.max_switch_s},
                        {"H_drift", s.reintegration.h_drift}};
  j["min_altitude_km"] = {{"earth", s.reintegration.min_altitude.earth_km},
                          {"moon", s.reintegration.min_altitude.moon_km}};
  Json stages = Json::array();
  for (const shooting::FuelStage& st : summary.stages) {
    stages.push_back({{"name", st.name},
                      {"termination", st.termination},
                      {"points", st.points},
                      {"evaluations", st.evaluations},
                      {"wall_s", st.wall_s}});
  }
  j["homotopy"] = {{"stages", stages},
                   {"last_tf", summary.last_tf},
                   {"last_eps", summary.last_eps},
                   {"wall_s", summary.wall_s}};
  return j;
}

std::string Report(const shooting::FuelSolution& s, const cr3bp::Case& c) {
  const double day = c.units.tu_s * kDaysPerTu;
  const double m_p = 1.0 - s.reintegration.m_final;
  const double mt_m_p = c.engine().MassFlow() * s.family_tf_min;
  std::string out = "# Minimum-fuel transfer, case " + c.name + "\n\n";
  out += "| | minimum time | minimum fuel |\n|---|---|---|\n";
  out += Format("| tf (TU) | %.8f | %.8f |\n", s.family_tf_min, s.tf);
  out += Format("| tf (days) | %.4f | %.4f |\n", s.family_tf_min * day, s.tf * day);
  out += Format("| m_p | %.6f | %.6f |\n", mt_m_p, m_p);
  out += Format("| final mass (kg) | %.3f | %.3f |\n",
                (1.0 - mt_m_p) * c.spacecraft.mass_kg,
                s.reintegration.m_final * c.spacecraft.mass_kg);
  out += Format("| N_rev | | %d |\n", s.reintegration.n_rev);
  out += Format("| min altitude over the Earth (km) | | %.1f |\n",
                s.reintegration.min_altitude.earth_km);
  out += Format("\nconverged: %s; re-integration |r - rf| %.1e LU, |v - vf| %.1e VU, lm(tf) %.1e, "
                "max |S| at switches %.1e\n",
                s.converged ? "yes" : "no",
                s.reintegration.pos_err,
                s.reintegration.vel_err,
                s.reintegration.lm_tf,
                s.reintegration.max_switch_s);
  out += "\n## Burns and coasts\n\n| arc | from (TU) | to (TU) | duration (TU) | duration (h) |\n"
         "|---|---|---|---|---|\n";
  for (const Arc& a : Arcs(s)) {
    out += Format("| %s | %.6f | %.6f | %.6f | %.2f |\n",
                  a.on ? "burn" : "coast",
                  a.t0,
                  a.t1,
                  a.t1 - a.t0,
                  (a.t1 - a.t0) * c.units.tu_s / 3600.0);
  }
  return out;
}

std::string SamplesCsv(const shooting::FuelSolution& s) {
  std::string out = "t,x,y,z,vx,vy,vz,m,u,S\n";
  for (const indirect::FuelSample& p : s.reintegration.samples) {
    out += Format("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  p.t, p.y[0], p.y[1], p.y[2], p.y[3], p.y[4], p.y[5], p.y[6], p.u, p.s);
  }
  return out;
}

// gnuplot figures: throttle and S against time, the trajectory (ECRF x-y) with burns and coasts
// in two colours, the mass.
void Plots(const cr3bp::Case& c, const std::filesystem::path& dir) {
  const std::string gp = Format(
      "set datafile separator ','\nset terminal pngcairo size 1000,700\n"
      "set output '%s'\nset multiplot layout 2,1\nset xlabel 't (TU)'\n"
      "set ylabel 'u'\nset yrange [-0.1:1.1]\nplot 'fuel.csv' every ::1 using 1:9 with lines "
      "lc rgb 'red' title 'throttle'\nset ylabel 'S'\nset autoscale y\n"
      "plot 'fuel.csv' every ::1 using 1:10 with lines lc rgb 'blue' title 'switching function', "
      "0 with lines lc rgb 'black' notitle\nunset multiplot\n"
      "set output '%s'\nset size ratio -1\nset xlabel 'x_E (LU)'\nset ylabel 'y (LU)'\n"
      "plot 'fuel.csv' every ::1 using ($2+%.12g):($9 > 0.5 ? $3 : 1/0) with points pt 7 ps 0.3 "
      "lc rgb 'red' title 'burn', 'fuel.csv' every ::1 using ($2+%.12g):($9 > 0.5 ? 1/0 : $3) "
      "with points pt 7 ps 0.3 lc rgb 'blue' title 'coast'\n"
      "set size noratio\nset output '%s'\nset xlabel 't (TU)'\nset ylabel 'mass fraction'\n"
      "plot 'fuel.csv' every ::1 using 1:8 with lines lc rgb 'black' title 'm'\n",
      "fuel_throttle.png",
      "fuel_trajectory.png",
      c.mu,
      c.mu,
      "fuel_mass.png");
  WriteFileAtomically((dir / "fuel.gp").string(), gp);
  const std::string command = "cd '" + dir.string() + "' && gnuplot fuel.gp > /dev/null 2>&1";
  if (std::system(command.c_str()) != 0) {
    std::printf("gnuplot failed or is missing: fuel plots skipped\n");
  } else {
    std::printf("wrote fuel_throttle.png, fuel_trajectory.png, fuel_mass.png\n");
  }
}

void PrintSolution(const shooting::FuelSolution& s, const cr3bp::Case& c) {
  const double m_p = 1.0 - s.reintegration.m_final;
  std::printf("%s: tf %.8f TU (%.4f days, %.4f tf_min), eps %g, m_p %.6f (min-time %.6f), "
              "final mass %.3f kg, %zu switches, N_rev %d, min altitude %.1f km\n"
              "  re-integration |r - rf| %.2e LU, |v - vf| %.2e VU, lm(tf) %.2e, max |S| at "
              "switches %.2e, H drift %.1e\n",
              s.converged ? "converged" : "not converged",
              s.tf,
              s.tf * c.units.tu_s * kDaysPerTu,
              s.family_tf_min > 0 ? s.tf / s.family_tf_min : 0.0,
              s.eps,
              m_p,
              c.engine().MassFlow() * s.family_tf_min,
              s.reintegration.m_final * c.spacecraft.mass_kg,
              s.reintegration.switches.size(),
              s.reintegration.n_rev,
              s.reintegration.min_altitude.earth_km,
              s.reintegration.pos_err,
              s.reintegration.vel_err,
              s.reintegration.lm_tf,
              s.reintegration.max_switch_s,
              s.reintegration.h_drift);
}

double ParseRatio(const std::string& text, const std::string& flag) {
  double value = 0.0;
  std::size_t used = 0;
  try {
    value = std::stod(text, &used);
  } catch (...) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(value)) {
    throw InputError(flag + " must be a finite number, got '" + text + "'");
  }
  return value;
}

}  // namespace

Action AddFuelCommand(CLI::App& app) {
  struct Flags {
    CaseOptions case_options;
    ApproxOptions approx;
    ShootOptions shoot;
    std::string from, out, tf_ratio, tf, sweep;
    int sweep_points = 6;
    bool no_plots = false;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "fuel", "minimum-fuel transfer at a fixed tf by homotopy from a minimum-time extremal");
  AddCaseOptions(cmd, &flags->case_options);
  cmd->add_option("--from", flags->from, "minimum-time indirect file (lt3b shoot --out)");
  cmd->add_option("--tf-ratio", flags->tf_ratio, "tf as a multiple of the family's minimum time");
  cmd->add_option("--tf", flags->tf, "tf in TU");
  cmd->add_option("--sweep", flags->sweep, "tf ratios A..B: the propellant-versus-tf curve");
  cmd->add_option("--sweep-points", flags->sweep_points, "points of --sweep (>= 2)");
  cmd->add_option("--out", flags->out, "output directory (default out/<case>-fuel)");
  cmd->add_flag("--no-plots", flags->no_plots, "skip the gnuplot figures");

  return [flags]() {
    const cr3bp::Case c = ResolveCase(flags->case_options);
    const int given = !flags->tf_ratio.empty() + !flags->tf.empty() + !flags->sweep.empty();
    if (given != 1) throw InputError("fuel needs exactly one of --tf-ratio, --tf and --sweep");
    std::vector<double> ratios;
    double tf_abs = 0.0;
    if (!flags->tf_ratio.empty()) {
      const double r = ParseRatio(flags->tf_ratio, "--tf-ratio");
      if (r < 1.0) {
        throw InputError(Format("--tf-ratio must be >= 1 (no transfer is faster than the minimum "
                                "time), got %g", r));
      }
      ratios.push_back(r);
    } else if (!flags->tf.empty()) {
      tf_abs = ParseRatio(flags->tf, "--tf");
      if (!(tf_abs > 0.0)) throw InputError(Format("--tf must be > 0 TU, got %g", tf_abs));
    } else {
      const std::size_t dots = flags->sweep.find("..");
      if (dots == std::string::npos) {
        throw InputError("--sweep must be A..B with 1 <= A < B, got '" + flags->sweep + "'");
      }
      const double a = ParseRatio(flags->sweep.substr(0, dots), "--sweep");
      const double b = ParseRatio(flags->sweep.substr(dots + 2), "--sweep");
      if (!(a >= 1.0 && b > a)) {
        throw InputError(Format("--sweep must be A..B with 1 <= A < B, got %g..%g", a, b));
      }
      if (flags->sweep_points < 2) {
        throw InputError(Format("--sweep-points must be >= 2, got %d", flags->sweep_points));
      }
      for (int k = 0; k < flags->sweep_points; ++k) {
        ratios.push_back(a + (b - a) * k / (flags->sweep_points - 1));
      }
    }
    // The minimum-time extremal.
    indirect::Costate lambda = indirect::Costate::Zero();
    double tf_min = 0.0;
    std::string source;
    if (!flags->from.empty()) {
      const shooting::IndirectSolutionFile file = shooting::IndirectSolutionFromJson(
          json_io::Parse(ReadFile(flags->from), flags->from), c, flags->from);
      if (!file.converged) {
        throw InputError(flags->from + ": converged: the minimum-time extremal did not converge");
      }
      // The fuel problem has a fixed target; a free-phase extremal ends elsewhere on the halo.
      if (file.arrival) {
        throw InputError(flags->from +
                         ": arrival: a free-phase extremal (kind halo); lt3b fuel needs the "
                         "fixed-point one (its fixed_point, or a file of --arrival point)");
      }
      if (!file.touches.empty()) {
        throw InputError(flags->from + ": touches: the minimum-time extremal touches the altitude "
                         "bound, and the fuel problem has no bound; give the family's "
                         "unconstrained extremal (verify's indirect_unconstrained.json, or shoot "
                         "--min-altitude-km off)");
      }
      lambda = file.lambda0;
      tf_min = file.tf;
      source = flags->from;
      std::printf("case %s from %s: N_rev %d, tf_min %.8f TU\n",
                  c.name.c_str(), flags->from.c_str(), file.n_rev, tf_min);
    } else {
      std::printf("== minimum-time extremal (approx, then shoot) ==\n");
      const ApproxRun run = RunApprox(c, flags->case_options.nrev, flags->approx);
      const ShotExtremal shot = Shoot(c, run.solution, flags->shoot, "approx");
      if (!shot.solution.converged) {
        std::printf("not converged: no minimum-time extremal to start from\n");
        return kExitRunFailed;
      }
      // The fuel problem knows no altitude bound: it starts from the unconstrained extremal.
      const shooting::IndirectSolution& start =
          shot.summary.unconstrained ? *shot.summary.unconstrained : shot.solution;
      lambda = start.lambda0;
      tf_min = start.tf;
      source = "lt3b shoot";
    }
    if (!flags->tf.empty()) {
      if (tf_abs < tf_min) {
        throw InputError(Format("--tf must be >= the family's minimum time %.8f TU, got %g",
                                tf_min, tf_abs));
      }
      ratios.push_back(tf_abs / tf_min);
    }
    const std::filesystem::path dir = flags->out.empty() ? "out/" + c.name + "-fuel" : flags->out;
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) throw InputError("--out: cannot create " + dir.string() + ": " + error.message());

    const shooting::ShootingProblem problem = shooting::ShootingProblem::FromCase(c);
    const shooting::FuelOptions options;
    std::vector<shooting::FuelSolution> solutions;
    std::vector<shooting::FuelSummary> summaries;
    bool all = true;
    for (std::size_t k = 0; k < ratios.size(); ++k) {
      const double tf = flags->tf.empty() ? ratios[k] * tf_min : tf_abs;
      shooting::FuelSummary summary;
      shooting::FuelSolution s =
          solutions.empty() || !solutions.back().converged
              ? shooting::SolveFuelFromMinimumTime(problem, lambda, tf_min, tf, options, &summary)
              : shooting::SolveFuelFromFuel(problem, solutions.back(), tf, options, &summary);
      std::printf("%s\n", summary.BriefReport().c_str());
      PrintSolution(s, c);
      if (!s.converged) {
        std::printf("not converged: last eps %g, last tf %.8f TU\n",
                    summary.last_eps, summary.last_tf);
        all = false;
      }
      solutions.push_back(s);
      summaries.push_back(summary);
      if (!s.converged && !flags->sweep.empty()) break;
    }
    if (flags->sweep.empty()) {
      const shooting::FuelSolution& s = solutions.back();
      WriteFileAtomically((dir / "fuel.json").string(),
                          json_io::Dump(FuelJson(s, summaries.back(), c, source)));
      WriteFileAtomically((dir / "fuel_report.md").string(), Report(s, c));
      WriteFileAtomically((dir / "fuel.csv").string(), SamplesCsv(s));
      std::printf("wrote fuel.json, fuel_report.md, fuel.csv in %s\n", dir.string().c_str());
      if (!flags->no_plots) Plots(c, dir);
    } else {
      std::string table = "| tf / tf_min | tf (TU) | tf (days) | m_p | final mass (kg) | switches | "
                          "converged | wall (s) |\n|---|---|---|---|---|---|---|---|\n";
      std::string dat;
      Json rows = Json::array();
      for (std::size_t k = 0; k < solutions.size(); ++k) {
        const auto& s = solutions[k];
        const double m_p = 1.0 - s.reintegration.m_final;
        table += Format("| %.4f | %.8f | %.4f | %.6f | %.3f | %zu | %s | %.1f |\n",
                        s.tf / tf_min, s.tf, s.tf * c.units.tu_s * kDaysPerTu, m_p,
                        s.reintegration.m_final * c.spacecraft.mass_kg,
                        s.reintegration.switches.size(), s.converged ? "yes" : "no",
                        summaries[k].wall_s);
        if (s.converged) dat += Format("%.10g %.10g\n", s.tf / tf_min, m_p);
        rows.push_back(FuelJson(s, summaries[k], c, source));
      }
      WriteFileAtomically((dir / "fuel_sweep.md").string(), table);
      WriteFileAtomically((dir / "fuel_sweep.json").string(), json_io::Dump(Json{{"points", rows}}));
      WriteFileAtomically((dir / "fuel_sweep.dat").string(), dat);
      std::printf("%s", table.c_str());
      if (!flags->no_plots) {
        WriteFileAtomically(
            (dir / "fuel_sweep.gp").string(),
            "set terminal pngcairo size 800,500\nset output 'fuel_sweep.png'\n"
            "set xlabel 'tf / tf_{min}'\nset ylabel 'propellant mass fraction m_p'\n"
            "plot 'fuel_sweep.dat' using 1:2 with linespoints pt 7 title '" + c.name + "'\n");
        const std::string command =
            "cd '" + dir.string() + "' && gnuplot fuel_sweep.gp > /dev/null 2>&1";
        std::printf("%s\n", std::system(command.c_str()) == 0 ? "wrote fuel_sweep.png"
                                                               : "gnuplot failed: plot skipped");
      }
    }
    return all ? 0 : kExitRunFailed;
  };
}

}  // namespace lt3b::app
