#include "approx/solution_io.h"

#include <gtest/gtest.h>

#include "cr3bp/case.h"
#include "cr3bp/file_io.h"
#include "cr3bp/input_error.h"
#include "cr3bp/json_io.h"

namespace lt3b::approx {
namespace {

ApproxSolution Sample(const cr3bp::Case& c) {
  ApproxSolution s;
  s.case_name = c.name;
  s.n_rev = 5;
  s.tf = 1.7;
  s.m_p = c.engine().MassFlow() * s.tf;
  s.law = FourierLaw(2, 1);
  const std::vector<double> coefficients = {0.1, -0.2, 0.3, 0.4, 0.5, 3.1, 0.01, -0.02};
  s.law.SetCoefficients(coefficients.data());
  s.terminal_error = {1e-12, -2e-12, 3e-13, 0.0, 1e-11, -1e-12};
  s.tolerance = c.approx.tolerance;
  s.min_altitude = {210.5, 60000.0};
  s.required_min_altitude_km = 200.0;
  return s;
}

TEST(SolutionIoTest, RoundTripsTheLawExactly) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const ApproxSolution s = Sample(c);
  const std::string text = json_io::Dump(ToJson(s, c, PolarIntegratorOptions(1e-13)));
  const ApproxSolution back = ApproxSolutionFromJson(json_io::Parse(text, "s.json"), c, "s.json");
  EXPECT_EQ(back.n_rev, s.n_rev);
  EXPECT_EQ(back.tf, s.tf);
  EXPECT_EQ(back.law.Coefficients(), s.law.Coefficients());
}

// Reading a file re-derives its figures from its law: a committed solution read back has the
// terminal errors and altitudes it was written with (the same re-integration), and a file whose
// figures were edited still reads as its law gives, not as it says.
TEST(SolutionIoTest, ReadingReintegratesTheLawAndTrustsNoFigure) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::string path = std::string(LT3B_SOURCE_DIR) + "/tests/data/10N_verify_approx.json";
  nlohmann::json j = json_io::Parse(ReadFile(path), path);
  const ApproxSolution back = ApproxSolutionFromJson(j, c, path);
  for (int i = 0; i < 6; ++i) {
    const std::string name(cr3bp::kTerminalNames[i]);
    EXPECT_NEAR(back.terminal_error[i], j.at("terminal_error").at(name).get<double>(), 1e-13)
        << name;
  }
  EXPECT_NEAR(back.min_altitude.earth_km, j.at("min_altitude_km").at("earth").get<double>(), 1e-6);
  EXPECT_GT(back.trajectory.size(), 100u);
  EXPECT_EQ(back.trajectory.back().t, back.tf);

  j["terminal_error"]["r"] = 0.5;
  j["min_altitude_km"]["earth"] = -1000.0;
  j["m_p"] = 0.9;
  const ApproxSolution edited = ApproxSolutionFromJson(j, c, path);
  EXPECT_EQ(edited.terminal_error, back.terminal_error);
  EXPECT_EQ(edited.min_altitude.earth_km, back.min_altitude.earth_km);
  EXPECT_EQ(edited.m_p, back.m_p);
}

TEST(SolutionIoTest, WritesTheDocumentedFields) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const nlohmann::json j = ToJson(Sample(c), c, PolarIntegratorOptions(1e-13));
  for (const char* key : {"kind",
                          "case",
                          "mu",
                          "engine",
                          "initial",
                          "target",
                          "tf",
                          "n_rev",
                          "m_p",
                          "fourier",
                          "terminal_error",
                          "tolerance",
                          "min_altitude_km",
                          "order",
                          "polished",
                          "seed",
                          "optimizer",
                          "evaluations",
                          "wall_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["kind"], "approx");
  EXPECT_TRUE(j["optimizer"].is_null());  // Sample's law was found by no swarm
  ApproxSolution by_swarm = Sample(c);
  by_swarm.optimizer = Optimizer::kSade;
  EXPECT_EQ(ToJson(by_swarm, c, PolarIntegratorOptions(1e-13))["optimizer"], "sade");
  EXPECT_EQ(j["order"], (nlohmann::json{2, 1}));
  EXPECT_EQ(j["terminal_error"]["thetadot"], 1e-11);
}

// Each malformed file is refused with the file and the field named.
// A file taken as it is or polished again keeps where its law came from: a verify --from
// wrote "polished": false, seed 0 and no optimiser for the seed-1 swarm's polished law.
TEST(SolutionIoTest, TheLawsProvenanceSurvivesReadingAndPolishingAgain) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  ApproxSolution s = Sample(c);
  s.polished = true;
  s.seed = 7;
  s.optimizer = Optimizer::kSade;
  const std::string text = json_io::Dump(ToJson(s, c, PolarIntegratorOptions(1e-13)));
  const ApproxSolution back = ApproxSolutionFromJson(json_io::Parse(text, "s.json"), c, "s.json");
  EXPECT_TRUE(back.polished);
  EXPECT_EQ(back.seed, 7u);
  EXPECT_EQ(back.optimizer, Optimizer::kSade);

  ApproxSolver::Options as_it_is = ApproxSolver::Options::FromCase(c);
  as_it_is.order_delta = s.law.delta.order();
  as_it_is.order_phi = s.law.phi.order();
  as_it_is.polish = false;
  ApproxSolver::Summary summary;
  const ApproxSolution taken = PolishFile(c, back, "s.json", as_it_is, &summary);
  EXPECT_TRUE(taken.polished);
  EXPECT_EQ(taken.seed, 7u);
  EXPECT_EQ(taken.optimizer, Optimizer::kSade);
  EXPECT_EQ(taken.law.Coefficients(), s.law.Coefficients());
}

TEST(SolutionIoTest, RejectsMalformedFiles) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const nlohmann::json good = ToJson(Sample(c), c, PolarIntegratorOptions(1e-13));
  struct Bad {
    const char* what;
    std::function<void(nlohmann::json&)> edit;
    const char* message;
  };
  const std::vector<Bad> cases = {
      {"kind",
       [](auto& j) { j["kind"] = "indirect"; },
       "f.json: kind must be \"approx\", got \"indirect\""},
      {"missing tf", [](auto& j) { j.erase("tf"); }, "f.json: tf is missing"},
      {"negative tf", [](auto& j) { j["tf"] = -1.0; }, "f.json: tf must be > 0, got -1.000000"},
      {"string n_rev", [](auto& j) { j["n_rev"] = "5"; }, "f.json: n_rev must be an integer"},
      {"other case", [](auto& j) { j["mu"] = 0.0121; }, "f.json: mu does not match case 10N"},
      {"short b",
       [](auto& j) { j["fourier"]["b"] = {0.1}; },
       "f.json: fourier.b must hold 2 numbers, got 1"},
      {"target", [](auto& j) { j["target"][0] = 0.9; }, "f.json: target does not match case 10N"},
      {"initial length",
       [](auto& j) {
         j["initial"] = {1, 2, 3};
       },
       "f.json: initial must hold 6 numbers, got 3"},
      {"optimizer",
       [](auto& j) { j["optimizer"] = "nelder"; },
       "f.json: optimizer is not an optimiser lt3b knows: 'nelder'"},
  };
  for (const Bad& bad : cases) {
    nlohmann::json j = good;
    bad.edit(j);
    try {
      ApproxSolutionFromJson(j, c, "f.json");
      ADD_FAILURE() << bad.what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), bad.message) << bad.what;
    }
  }
}

TEST(SolutionIoTest, RejectsTextThatIsNotJson) {
  try {
    json_io::Parse("{\"tf\": ", "bad.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.json: not valid JSON", 0), 0u) << e.what();
  }
}

TEST(SolutionIoTest, CsvHasOneRowPerSampleAndTheDocumentedColumns) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  ApproxSolution s = Sample(c);
  s.trajectory.samples.resize(3);
  for (int i = 0; i < 3; ++i) {
    s.trajectory.samples[i].t = 0.1 * i;
    s.trajectory.samples[i].state = c.initial;
  }
  const std::string csv = TrajectoryCsv(s, c.mu);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,x,y,z,vx,vy,vz,rE,thetaE,zE,rE_dot,thetaE_dot,zE_dot,m,delta,phi,ux,uy,uz");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

}  // namespace
}  // namespace lt3b::approx
