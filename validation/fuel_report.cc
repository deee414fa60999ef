// The files, report and figures of a minimum-fuel solution and of a propellant-versus-tf sweep
// (lt3b fuel; shooting/README.md, "Minimum fuel").

#include "validation/fuel_report.h"

#include <string>
#include <vector>

#include "cr3bp/format.h"
#include "cr3bp/integrator.h"
#include "cr3bp/json_io.h"
#include "indirect/min_time_system.h"

namespace lt3b::validation {
namespace {

using json_io::Json;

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

// The shallowest crossing's |dS/dt|, "-" without switches.
std::string MinSwitchRate(const shooting::FuelReintegration& r) {
  return r.switches.empty() ? "-" : Format("%.2e", r.min_switch_rate);
}

}  // namespace

Json FuelToJson(const shooting::FuelSolution& s,
                const shooting::FuelSummary& summary,
                const cr3bp::Case& c,
                const std::string& source) {
  const cr3bp::IntegratorOptions reintegration = shooting::FuelOptions{}.reintegration;
  Json j = json_io::SolutionHeader("fuel", c);
  j["description"] =
      "Minimum-fuel extremal at fixed tf (shooting/README.md, Minimum fuel). lambda0 = "
      "[lr_x, lr_y, lr_z, lv_x, lv_y, lv_z, lm] at t = 0, synodic, cost multiplier 1, m(0) = 1. "
      "Switching function S = 1 - c |lv| / m - lm; throttle u = 1 where S < 0, u = 0 where S > 0 "
      "(eps = 0), u = clamp((eps - S) / (2 eps), 0, 1) for eps > 0; thrust direction -lv/|lv|; "
      "r' = v, v' = g + h + (u tmax/m) alpha, m' = -u tmax/c, lr' = -G lv, lv' = -lr - Hv^T lv, "
      "lm' = -u tmax |lv| / m^2. Boundary conditions: r(tf), v(tf) = target, lm(tf) = 0. "
      "reintegration: the extremal integrated again from lambda0 with the sign rule (" +
      std::string(cr3bp::ToString(reintegration.stepper)) +
      Format(
          ", relative and absolute tolerance %g per component), switches located as events; "
          "converged means pos_err, vel_err, |lm_tf| <= %g. dS_dt at each switch, and "
          "min_switch_rate over them: an integration error dS in S moves a switch by "
          "dS / |dS/dt|, so the end point is most sensitive to the integration where that rate "
          "is small.",
          reintegration.rel_tolerance,
          shooting::FuelOptions{}.position_tolerance);
  j["source"] = source;
  j["converged"] = s.converged;
  j["status"] = std::string(shooting::ToString(summary.termination));
  j["message"] = summary.message;
  j["tf"] = s.tf;
  j["tf_days"] = s.tf * c.units.TimeUnitDays();
  j["tf_ratio"] = s.family_tf_min > 0.0 ? s.tf / s.family_tf_min : 0.0;
  j["family_tf_min"] = s.family_tf_min;
  j["eps"] = s.eps;
  j["lambda0"] = std::vector<double>(s.lambda0.data(), s.lambda0.data() + 7);
  Json switches = Json::array();
  for (const indirect::FuelSwitch& w : s.reintegration.switches) {
    switches.push_back({{"t", w.t}, {"to", w.to_on ? "on" : "off"}, {"S", w.s}, {"dS_dt", w.rate}});
  }
  j["switches"] = switches;
  const double m_p = 1.0 - s.reintegration.m_final;
  j["m_p"] = m_p;
  j["m_final_kg"] = s.reintegration.m_final * c.spacecraft.mass_kg;
  j["min_time_m_p"] = c.engine().MassFlow() * s.family_tf_min;
  j["n_rev"] = s.reintegration.n_rev;
  j["reintegration"] = {
      {"pos_err", s.reintegration.pos_err},
      {"vel_err", s.reintegration.vel_err},
      {"lm_tf", s.reintegration.lm_tf},
      {"max_switch_S", s.reintegration.max_switch_s},
      {"min_switch_rate",
       s.reintegration.switches.empty() ? Json(nullptr) : Json(s.reintegration.min_switch_rate)},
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

std::string FuelReportMarkdown(const shooting::FuelSolution& s, const cr3bp::Case& c) {
  const double day = c.units.TimeUnitDays();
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
  out += Format(
      "\nconverged: %s; re-integration |r - rf| %.1e LU, |v - vf| %.1e VU, lm(tf) %.1e, "
      "max |S| at switches %.1e, min |dS/dt| at switches %s /TU\n",
      s.converged ? "yes" : "no",
      s.reintegration.pos_err,
      s.reintegration.vel_err,
      s.reintegration.lm_tf,
      s.reintegration.max_switch_s,
      MinSwitchRate(s.reintegration).c_str());
  out +=
      "\n## Burns and coasts\n\n| arc | from (TU) | to (TU) | duration (TU) | duration (h) |\n"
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

std::string FuelSamplesCsv(const shooting::FuelSolution& s) {
  std::string out = "t,x,y,z,vx,vy,vz,m,u,S\n";
  for (const indirect::FuelSample& p : s.reintegration.samples) {
    out += Format("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  p.t,
                  p.y[0],
                  p.y[1],
                  p.y[2],
                  p.y[3],
                  p.y[4],
                  p.y[5],
                  p.y[6],
                  p.u,
                  p.s);
  }
  return out;
}

// The figures of one solution (fuel.csv): throttle and S against time, the trajectory (ECRF x-y)
// with burns and coasts in two colours, the mass.
PlotResult PlotFuel(const cr3bp::Case& c, const std::string& dir) {
  GnuplotJob job;
  job.images = {"fuel_throttle.png", "fuel_trajectory.png", "fuel_mass.png"};
  job.script_file = "fuel.gp";
  job.files = {
      {"fuel.gp",
       Format("set datafile separator ','\nset terminal pngcairo size 1000,700\n"
              "set output '%s.tmp'\nset multiplot layout 2,1\nset xlabel 't (TU)'\n"
              "set ylabel 'u'\nset yrange [-0.1:1.1]\nplot 'fuel.csv' every ::1 using 1:9 "
              "with lines lc rgb 'red' title 'throttle'\nset ylabel 'S'\nset autoscale y\n"
              "plot 'fuel.csv' every ::1 using 1:10 with lines lc rgb 'blue' title "
              "'switching function', 0 with lines lc rgb 'black' notitle\nunset multiplot\n"
              "set output '%s.tmp'\nset size ratio -1\nset xlabel 'x_E (LU)'\n"
              "set ylabel 'y (LU)'\nplot 'fuel.csv' every ::1 using ($2+%.12g):($9 > 0.5 "
              "? $3 : 1/0) with points pt 7 ps 0.3 lc rgb 'red' title 'burn', 'fuel.csv' "
              "every ::1 using ($2+%.12g):($9 > 0.5 ? 1/0 : $3) with points pt 7 ps 0.3 "
              "lc rgb 'blue' title 'coast'\nset size noratio\nset output '%s.tmp'\n"
              "set xlabel 't (TU)'\nset ylabel 'mass fraction'\nplot 'fuel.csv' every ::1 "
              "using 1:8 with lines lc rgb 'black' title 'm'\nunset output\n",
              job.images[0].c_str(),
              job.images[1].c_str(),
              c.mu,
              c.mu,
              job.images[2].c_str())}};
  return RunGnuplot(job, dir);
}

std::string FuelSolutionText(const shooting::FuelSolution& s, const cr3bp::Case& c) {
  const double m_p = 1.0 - s.reintegration.m_final;
  return Format(
      "%s: tf %.8f TU (%.4f days, %.4f tf_min), eps %g, m_p %.6f (min-time %.6f), "
      "final mass %.3f kg, %zu switches, N_rev %d, min altitude %.1f km\n"
      "  re-integration |r - rf| %.2e LU, |v - vf| %.2e VU, lm(tf) %.2e, max |S| at "
      "switches %.2e, H drift %.1e",
      s.converged ? "converged" : "not converged",
      s.tf,
      s.tf * c.units.TimeUnitDays(),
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

std::string FuelFamiliesMarkdown(const std::vector<FuelFamilyRun>& runs,
                                 const cr3bp::Case& c,
                                 const std::string& ladder_dir) {
  const shooting::FuelSolution* best = nullptr;
  for (const FuelFamilyRun& r : runs) {
    const shooting::FuelSolution& s = r.points.back().solution;
    if (r.status == FuelRunStatus::kConverged &&
        (best == nullptr || s.reintegration.m_final > best->reintegration.m_final)) {
      best = &s;
    }
  }
  const double days = c.units.TimeUnitDays();
  std::string table =
      Format("## Minimum fuel from each family, case %s at %g N (the families of %s)\n\n",
             c.name.c_str(),
             c.spacecraft.thrust_n,
             ladder_dir.c_str());
  table +=
      "| family N_rev | tf_min (days) | tf (days) | tf / tf_min | m_p | propellant (kg) | "
      "switches | N_rev | converged |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const FuelFamilyRun& r : runs) {
    const shooting::FuelSolution& s = r.points.back().solution;
    const bool bold = &s == best;
    const double m_p = 1.0 - s.reintegration.m_final;
    table += Format("| %s%d%s | %.4f | %.4f | %.4f | %.6f | %.3f | %zu | %d | %s |\n",
                    bold ? "**" : "",
                    r.n_rev,
                    bold ? "**" : "",
                    s.family_tf_min * days,
                    s.tf * days,
                    s.tf / s.family_tf_min,
                    m_p,
                    m_p * c.spacecraft.mass_kg,
                    s.reintegration.switches.size(),
                    s.reintegration.n_rev,
                    r.status == FuelRunStatus::kConverged ? "yes" : "no");
  }
  return table;
}

std::string FuelSweepMarkdown(const std::vector<shooting::FuelSweepPoint>& points,
                              const cr3bp::Case& c,
                              int family_n_rev,
                              double tf_min,
                              const std::string& source) {
  // The heading is what READMEs quote the table by (scripts/docs).
  std::string table = Format(
      "## Propellant against flight time, case %s, N_rev %d family (tf_min %.8f TU, from "
      "%s)\n\n",
      c.name.c_str(),
      family_n_rev,
      tf_min,
      source.c_str());
  table +=
      "| tf / tf_min | tf (TU) | tf (days) | m_p | final mass (kg) | switches | "
      "min abs dS/dt at a switch (/TU) | N_rev | converged | wall (s) |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const shooting::FuelSweepPoint& p : points) {
    const shooting::FuelSolution& s = p.solution;
    table += Format("| %.4f | %.8f | %.4f | %.6f | %.3f | %zu | %s | %d | %s | %.1f |\n",
                    s.tf / tf_min,
                    s.tf,
                    s.tf * c.units.TimeUnitDays(),
                    1.0 - s.reintegration.m_final,
                    s.reintegration.m_final * c.spacecraft.mass_kg,
                    s.reintegration.switches.size(),
                    MinSwitchRate(s.reintegration).c_str(),
                    s.reintegration.n_rev,
                    s.converged ? "yes" : "no",
                    p.summary.wall_s);
  }
  return table;
}

Json FuelSweepToJson(const std::vector<shooting::FuelSweepPoint>& points,
                     const cr3bp::Case& c,
                     const std::string& source) {
  Json rows = Json::array();
  for (const shooting::FuelSweepPoint& p : points) {
    rows.push_back(FuelToJson(p.solution, p.summary, c, source));
  }
  return Json{{"points", rows}};
}

PlotResult PlotFuelSweep(const std::vector<shooting::FuelSweepPoint>& points,
                         const cr3bp::Case& c,
                         const std::string& dir) {
  // The curve is the family's: its converged points only.
  std::string dat;
  for (const shooting::FuelSweepPoint& p : points) {
    const shooting::FuelSolution& s = p.solution;
    if (s.converged && !p.other_family) {
      dat += Format("%.10g %.10g\n", s.tf / s.family_tf_min, 1.0 - s.reintegration.m_final);
    }
  }
  GnuplotJob job;
  job.images = {"fuel_sweep.png"};
  job.script_file = "fuel_sweep.gp";
  job.files = {{"fuel_sweep.dat", dat},
               {"fuel_sweep.gp",
                "set terminal pngcairo size 800,500\nset output 'fuel_sweep.png.tmp'\n"
                "set xlabel 'tf / tf_{min}'\nset ylabel 'propellant mass fraction m_p'\n"
                "plot 'fuel_sweep.dat' using 1:2 with linespoints pt 7 title " +
                    GnuplotQuoted(c.name) + "\nunset output\n"}};
  return RunGnuplot(job, dir);
}

FuelFile ReadFuelFile(const Json& document,
                      const std::string& source,
                      const cr3bp::Case& c,
                      const cr3bp::IntegratorOptions& reintegration) {
  const json_io::Reader file(document, source);
  json_io::CheckSolutionHeader(file, "fuel", c);
  FuelFile out;
  out.tf = json_io::FinalTime(file, c);
  out.eps = file.Number("eps");
  if (out.eps < 0.0) file.Fail("eps", Format("must be >= 0 (0: bang-bang), got %g", out.eps));
  out.converged = file.Boolean("converged");
  const std::vector<double> lambda = file.Numbers("lambda0", 7);
  for (int i = 0; i < 7; ++i) out.lambda0[i] = lambda[i];
  out.reintegration = shooting::ReintegrateFuel(
      shooting::ShootingProblem::FromCase(c), reintegration, out.lambda0, out.tf, out.eps);
  return out;
}

cr3bp::Trajectory FuelTrajectory(const std::vector<indirect::FuelSample>& samples) {
  cr3bp::Trajectory out;
  for (const indirect::FuelSample& s : samples) {
    out.samples.push_back(
        {s.t, s.y.head<6>(), s.y[6], s.u * indirect::MinTimeSystem::ThrustDirection(s.y)});
  }
  return out;
}

}  // namespace lt3b::validation
