#include "indirect/guess_io.h"

#include <vector>

#include "cr3bp/json_io.h"

namespace lt3b::indirect {
namespace {

using json_io::Json;

Json FitJson(const AngleFit& fit) {
  return {{"rms_deg", fit.rms_deg}, {"max_deg", fit.max_deg}, {"most_deg", fit.most_deg}};
}

AngleFit FitFromJson(const json_io::Reader& r) {
  return {r.Number("rms_deg"), r.Number("max_deg"), r.Number("most_deg")};
}

template <typename Vector>
Json Array(const Vector& v) {
  return Json(std::vector<double>(v.data(), v.data() + v.size()));
}

}  // namespace

Json GuessToJson(const CostateGuess& guess,
                 const cr3bp::Case& c,
                 int n_rev,
                 const std::string& source,
                 const EstimateOptions& options) {
  Json j = json_io::SolutionHeader(kGuessKind, c);
  j["description"] =
      "Initial costates of the minimum-time problem (METHOD.md section 2) in the synodic "
      "frame, cost multiplier 1: H = lr.v + lv.(g(r) + h(v) + (tmax/m) alpha) - lm tmax/c + 1 "
      "with u = 1 and alpha = -lv/|lv|; lambda0 = [lr_x, lr_y, lr_z, lv_x, lv_y, lv_z, lm] at "
      "t = 0 gives H = 0 and lm(tf) = 0 on its own extremal. m is the mass fraction, time in "
      "TU. lambda0_unit = [1, lambda0] / |[1, lambda0]|. fit: angle between the extremal's "
      "thrust and the approximate solution's at its samples: time-weighted RMS, max, and the "
      "angle it stays within for most_fraction of the time.";
  j["source"] = source;
  j["n_rev"] = n_rev;
  j["frame"] = "synodic";
  j["tf"] = guess.tf;
  j["lambda0_order"] = {"lr_x", "lr_y", "lr_z", "lv_x", "lv_y", "lv_z", "lm"};
  j["lambda0"] = Array(guess.lambda0);
  j["lambda0_unit"] = Array(guess.UnitForm());
  j["fit"] = FitJson(guess.extremal_fit);
  j["fit"]["most_fraction"] = kMostOfArc;
  j["path_fit"] = FitJson(guess.path_fit);
  j["refined"] = guess.refined;
  j["integrator"] = {{"method", "RKF78, error per component <= abs + rel |y|"},
                     {"abs_tolerance", options.propagation.abs_tolerance},
                     {"rel_tolerance", options.propagation.rel_tolerance}};
  return j;
}

CostateGuessFile GuessFromJson(const Json& j, const cr3bp::Case& c, const std::string& source) {
  const json_io::Reader file(j, source);
  json_io::CheckSolutionHeader(file, kGuessKind, c);
  CostateGuessFile out;
  out.source = file.String("source");
  out.n_rev = file.Integer("n_rev", 0, json_io::kMaxNrev);
  out.tf = json_io::FinalTime(file, c);
  const std::vector<double> lambda0 = file.Numbers("lambda0", 7);
  for (int i = 0; i < 7; ++i) out.lambda0[i] = lambda0[i];
  out.extremal_fit = FitFromJson(file.Object("fit"));
  out.path_fit = FitFromJson(file.Object("path_fit"));
  out.refined = file.Boolean("refined");
  return out;
}

CostateGuess CostateGuessFile::ToGuess() const {
  CostateGuess guess;
  guess.status = EstimateStatus::kSuccess;
  guess.message = "read from " + source;
  guess.lambda0 = lambda0;
  guess.tf = tf;
  guess.path_fit = path_fit;
  guess.extremal_fit = extremal_fit;
  guess.refined = refined;
  return guess;
}

std::string FileKind(const Json& j) {
  if (!j.is_object()) return "";
  const auto kind = j.find("kind");
  return kind != j.end() && kind->is_string() ? kind->get<std::string>() : "";
}

}  // namespace lt3b::indirect
