#include "validation/scan.h"

#include <gtest/gtest.h>

#include <string>

#include "cr3bp/case.h"

namespace lt3b::validation {
namespace {

// A scan of two guides, the first not shot (its costate estimate failed, say), the second shot;
// no family, so that the file and the page are the rows' alone.
ScanResult TwoRows() {
  ScanResult scan;
  ScanRow not_shot;
  not_shot.n_rev = 4;
  not_shot.approx_feasible = true;
  not_shot.approx_tf = 1.9386876477031803;
  not_shot.method = "direct";
  not_shot.file = "scan_n4_indirect.json";
  scan.rows.push_back(not_shot);
  ScanRow shot;
  shot.n_rev = 5;
  shot.approx_feasible = true;
  shot.approx_tf = 1.7597425515470442;
  shot.shot = true;
  shot.solution.tf = 1.6375;
  shot.solution.m_p = 0.1394;
  shot.solution.reintegration.n_rev = 5;
  shot.solution.reintegration.min_altitude = {-30.2, 62060.8};
  shot.solution.converged = true;
  shot.method = "direct";
  shot.file = "scan_n5_indirect.json";
  scan.rows.push_back(shot);
  return scan;
}

// A row that was not shot has no extremal: scan.json says null where it said the empty
// solution's 0 (tf 0 reads as an instant transfer), and the page says "-"; a shot row keeps its
// figures.
TEST(ScanTest, ARowNotShotHasNoExtremalFigures) {
  const cr3bp::Case c = cr3bp::BuiltinCase("10N");
  const ScanResult scan = TwoRows();
  const nlohmann::json j = ToJson(c, scan);
  const nlohmann::json& none = j.at("rows").at(0);
  for (const char* key :
       {"tf", "m_p", "extremal_n_rev", "min_altitude_km", "min_altitude_moon_km"}) {
    EXPECT_TRUE(none.at(key).is_null()) << key << ": " << none.at(key);
  }
  EXPECT_EQ(none.at("converged"), false);
  EXPECT_EQ(none.at("approx_tf"), 1.9386876477031803);
  const nlohmann::json& shot = j.at("rows").at(1);
  EXPECT_EQ(shot.at("tf"), 1.6375);
  EXPECT_EQ(shot.at("m_p"), 0.1394);
  EXPECT_EQ(shot.at("extremal_n_rev"), 5);
  EXPECT_EQ(shot.at("min_altitude_km"), -30.2);

  const std::string md = ToMarkdown(c, scan);
  EXPECT_NE(md.find("\n| 4 | 1.938688 | - | - | - | - | no | | |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("\n| 5 | 1.759743 | 1.63750000 | 0.139400 | -30.2 | 5 | yes | direct | "
                    "scan_n5_indirect.json |\n"),
            std::string::npos)
      << md;
}

}  // namespace
}  // namespace lt3b::validation
