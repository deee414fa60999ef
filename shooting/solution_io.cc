#include "shooting/solution_io.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "cr3bp/json_io.h"

namespace lt3b::shooting {
namespace {

using json_io::Json;

template <typename Vector>
Json Array(const Vector& v) {
  return Json(std::vector<double>(v.data(), v.data() + v.size()));
}

}  // namespace

Json ToJson(const IndirectSolution& s, const SolveRecord& record, const cr3bp::Case& c) {
  Json j = json_io::SolutionHeader("indirect", c);
  j["description"] =
      "Minimum-time extremal (METHOD.md section 2) by shooting. lambda0 = [lr_x, lr_y, lr_z, "
      "lv_x, lv_y, lv_z, lm] at t = 0 in the synodic frame with cost multiplier 1 (H = 0), "
      "thrust always on along -lv/|lv| at tmax, m(0) = 1. residual: [r(tf) - rf (3), "
      "v(tf) - vf (3), lm(tf), H(0)] at the solver's last point, in its unit-norm form. "
      "reintegration: the extremal integrated again from lambda0 over [0, tf] at a tighter "
      "tolerance; converged means pos_err < 1e-9 LU and vel_err < 1e-9 VU there. "
      "min_altitude_km at the located periapses over each primary (negative: below the surface). n_rev "
      "counted as in METHOD.md section 3.3.";
  j["source"] = record.source;
  j["method"] = record.method;
  j["converged"] = s.converged;
  j["status"] = std::string(ToString(record.status));
  j["message"] = record.message;
  j["tf"] = s.tf;
  j["m_p"] = s.m_p;
  j["n_rev"] = s.reintegration.n_rev;
  j["lambda0"] = Array(s.lambda0);
  j["residual"] = Array(s.residual);
  j["reintegration"] = {{"pos_err", s.reintegration.pos_err},
                        {"vel_err", s.reintegration.vel_err},
                        {"lm_tf", s.reintegration.lm_tf},
                        {"H0", s.reintegration.h0},
                        {"H_drift", s.reintegration.h_drift}};
  j["min_altitude_km"] = {{"earth", s.reintegration.min_altitude.earth_km},
                          {"moon", s.reintegration.min_altitude.moon_km}};
  j["iterations"] = record.iterations;
  j["wall_s"] = record.wall_s;
  return j;
}

IndirectSolutionFile IndirectSolutionFromJson(const Json& j, const cr3bp::Case& c,
                                              const std::string& source) {
  const json_io::Reader file(j, source);
  json_io::CheckSolutionHeader(file, "indirect", c);
  IndirectSolutionFile out;
  out.tf = json_io::FinalTime(file, c);
  // Any int: an unconverged extremal written by lt3b itself may wind backwards.
  out.n_rev = file.Integer("n_rev");
  out.converged = file.Boolean("converged");
  const std::vector<double> lambda = file.Numbers("lambda0", indirect::Costate::RowsAtCompileTime);
  out.lambda0 = Eigen::Map<const indirect::Costate>(lambda.data());
  if (out.lambda0.segment<3>(3).norm() == 0.0) {
    file.Fail("lambda0", "lv = lambda0[3:6] must not be zero: it sets the thrust direction");
  }
  return out;
}

std::string TrajectoryCsv(const cr3bp::Trajectory& t) {
  std::string out = "t,x,y,z,vx,vy,vz,m,ux,uy,uz\n";
  char line[512];
  for (const cr3bp::TrajectorySample& p : t.samples) {
    std::snprintf(line,
                  sizeof line,
                  "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  p.t,
                  p.state[0],
                  p.state[1],
                  p.state[2],
                  p.state[3],
                  p.state[4],
                  p.state[5],
                  p.mass,
                  p.thrust[0],
                  p.thrust[1],
                  p.thrust[2]);
    out += line;
  }
  return out;
}

}  // namespace lt3b::shooting
