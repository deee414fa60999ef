#include "validation/plot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>

#include "cr3bp/case.h"
#include "cr3bp/dynamics.h"
#include "cr3bp/file_io.h"

namespace lt3b::validation {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lt3b_plot_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static bool HaveGnuplot() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

  fs::path dir_;
};

// n samples of an Earth-centred ellipse (semi-major axis a, eccentricity e) over revolutions
// turns, perigee at t = 0, thrust along the ECRF transverse axis and mass falling linearly.
// Kepler's equation is solved by fixed-point iteration (contractive for e < 1). Not a solution of
// the CR3BP: the plots only draw what they are given.
cr3bp::Trajectory Ellipse(const cr3bp::Case& c, int n, double a, double e, double revolutions) {
  cr3bp::Trajectory t;
  const double tf = 0.5;
  for (int i = 0; i < n; ++i) {
    const double time = tf * i / (n - 1);
    const double mean = 2.0 * std::numbers::pi * revolutions * time / tf;
    double ecc = mean;
    for (int k = 0; k < 100; ++k) ecc = mean + e * std::sin(ecc);
    const double x = a * (std::cos(ecc) - e);
    const double y = a * std::sqrt(1.0 - e * e) * std::sin(ecc);
    const double theta = std::atan2(y, x);
    cr3bp::TrajectorySample s;
    s.t = time;
    s.state << x - c.mu, y, 0.01 * std::sin(mean), 0.0, 0.0, 0.0;
    s.mass = 1.0 - 0.1 * time;
    s.thrust = cr3bp::TransverseAxis(theta);
    t.samples.push_back(s);
  }
  return t;
}

// The rows of plots.dat (comment and blank lines skipped), each the 8 columns of the header.
std::vector<std::vector<double>> DataRows(const fs::path& file) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(ReadFile(file.string()));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::vector<double> row;
    for (double v; fields >> v;) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

TEST_F(PlotTest, WritesValidPngAndSvgFiles) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const std::vector<PlotSeries> series = {{"approx 'one'", Ellipse(c, 300, 0.06, 0.5, 3.0), {}},
                                          {"indirect_two", Ellipse(c, 200, 0.07, 0.4, 3.0), {}}};
  const PlotResult result = PlotSolutions(c, series, dir_.string());
  ASSERT_TRUE(result.gnuplot_found);
  EXPECT_EQ(result.message, "10 plots in " + dir_.string());
  EXPECT_EQ(result.files.size(), 12u);  // data, script and 5 figures in 2 formats

  // These figures are 35-95 kB as PNG (measured with gnuplot 5.4); 1 kB is far
  // below any drawn figure and above an empty or truncated file.
  constexpr std::uintmax_t kMinImageBytes = 1024;
  const std::string png_magic = "\x89PNG\r\n\x1a\n";
  for (const char* name : {"trajectory_xy", "trajectory_3d", "thrust", "mass", "altitude"}) {
    SCOPED_TRACE(name);
    const fs::path png = dir_ / (std::string(name) + ".png");
    const fs::path svg = dir_ / (std::string(name) + ".svg");
    ASSERT_TRUE(fs::exists(png));
    ASSERT_TRUE(fs::exists(svg));
    EXPECT_GT(fs::file_size(png), kMinImageBytes);
    EXPECT_EQ(ReadFile(png.string()).substr(0, 8), png_magic);
    const std::string svg_text = ReadFile(svg.string());
    EXPECT_NE(svg_text.find("<svg"), std::string::npos);
    EXPECT_NE(svg_text.find("</svg>"), std::string::npos);  // complete, not cut off
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(dir_)) {
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  }
}

// Transverse thrust: a_theta = (Tmax / m) in mm/s^2 and a_r = a_z = 0 at every row.
TEST_F(PlotTest, DataHoldsThrustAccelerationInEcrfAxes) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const cr3bp::Trajectory t = Ellipse(c, 100, 0.06, 0.5, 1.0);
  PlotOptions options;
  options.svg = false;
  ASSERT_TRUE(PlotSolutions(c, {{"one", t, {}}}, dir_.string(), options).gnuplot_found);
  const auto rows = DataRows(dir_ / "plots.dat");
  ASSERT_EQ(rows.size(), t.size());  // 100 samples over one revolution: all kept
  const double to_mm_s2 = 1e3 * c.units.AccelerationUnitMps2();
  // 6 significant digits are printed for the accelerations.
  constexpr double kPrinted = 1e-5;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE(i);
    ASSERT_EQ(rows[i].size(), 9u);
    const double expected = c.engine().tmax / t.samples[i].mass * to_mm_s2;
    EXPECT_NEAR(rows[i][0], t.samples[i].t, 1e-9);
    EXPECT_NEAR(rows[i][1], t.samples[i].state[0] + c.mu, 1e-9);  // ECRF x
    EXPECT_NEAR(rows[i][4], 0.0, kPrinted * expected);
    EXPECT_NEAR(rows[i][5], expected, kPrinted * expected);
    EXPECT_NEAR(rows[i][6], 0.0, kPrinted * expected);
    EXPECT_NEAR(rows[i][7], t.samples[i].mass, 1e-9);
    // The altitude over the Earth, km, from the ECRF position (9 significant digits).
    const double altitude_km =
        std::hypot(rows[i][1], rows[i][2], rows[i][3]) * c.units.lu_km - cr3bp::kEarthRadiusKm;
    EXPECT_NEAR(rows[i][8], altitude_km, 1e-8 * c.units.lu_km);
  }
}

// 200001 samples over 5 revolutions of an eccentric orbit: the plot keeps a few thousand, and the
// perigee passes are among them.
TEST_F(PlotTest, LongTrajectoriesAreThinnedKeepingThePerigees) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const cr3bp::Trajectory t = Ellipse(c, 200001, 0.06, 0.7, 5.0);
  PlotOptions options;
  options.svg = false;
  ASSERT_TRUE(PlotSolutions(c, {{"long", t, {}}}, dir_.string(), options).gnuplot_found);
  const auto rows = DataRows(dir_ / "plots.dat");
  // 1 degree of polar angle (1800) or 1/1000 of the time (1000) per point, plus the perigees.
  EXPECT_LT(rows.size(), 3000u);
  EXPECT_GT(rows.size(), 1000u);
  const double perigee = 0.06 * (1.0 - 0.7);
  int perigee_rows = 0;
  for (const auto& row : rows) {
    // The samples next to a perigee are 3e-7 farther (relative); the printed 9 digits are good
    // to 1e-9 relative.
    if (std::hypot(row[1], row[2], row[3]) < perigee * (1.0 + 1e-7)) ++perigee_rows;
  }
  EXPECT_EQ(perigee_rows, 6);  // at t = 0 and after each of the 5 revolutions (n - 1 = 5 x 40000)
}

TEST_F(PlotTest, MissingGnuplotSkipsWithoutThrowing) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  PlotOptions options;
  options.gnuplot = "lt3b-no-such-gnuplot";
  PlotResult result;
  EXPECT_NO_THROW(result = PlotSolutions(
                      c, {{"one", Ellipse(c, 10, 0.06, 0.5, 1.0), {}}}, dir_.string(), options));
  EXPECT_FALSE(result.gnuplot_found);
  EXPECT_EQ(result.message, "gnuplot not found: plots skipped");
  EXPECT_TRUE(result.files.empty());
  EXPECT_FALSE(fs::exists(dir_));
}

// A gnuplot that fails (here: exits with 1 at once) leaves the data and script but no image.
TEST_F(PlotTest, FailingGnuplotLeavesNoImage) {
  if (!fs::exists("/bin/false")) GTEST_SKIP() << "no /bin/false";
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  PlotOptions options;
  options.gnuplot = "/bin/false";
  const PlotResult result =
      PlotSolutions(c, {{"one", Ellipse(c, 10, 0.06, 0.5, 1.0), {}}}, dir_.string(), options);
  EXPECT_TRUE(result.gnuplot_found);
  EXPECT_EQ(result.message.rfind("/bin/false exited with 1: plots not written", 0), 0u)
      << result.message;
  EXPECT_EQ(
      result.files,
      (std::vector<std::string>{(dir_ / "plots.dat").string(), (dir_ / "plots.gp").string()}));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 2);
}

}  // namespace
}  // namespace lt3b::validation
