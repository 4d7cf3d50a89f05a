// bench/quality/quality_report: the table and the JSON of a result made by hand.
#include "bench/quality/quality_report.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace choreo::bench {
namespace {

QualityResult Result() {
  QualityResult r;
  r.database.folder = "DB";
  r.database.dances = 40;
  r.database.dist_k = 10.5;
  r.database.beat_align = 0.75;
  r.database.jump_p99 = 0.2;
  r.database.jerk_p99 = 19000;
  QualityColumn generated;
  generated.set = "real songs", generated.method = "default";
  generated.dances = 50, generated.songs = 7;
  generated.fid_k_corrected = 12.345, generated.fid_g = 3.0;
  generated.stretch_in_range = 0.851;
  generated.junctions = 900, generated.transition_share = 0.25;
  generated.jump_outlier_share = 0.0, generated.jerk_outlier_share = 0.01;
  QualityColumn control;
  control.set = "shuffled", control.method = "(control)";
  control.dances = 50, control.fid_g = 1.1e16;
  r.columns = {generated, control};
  r.notes = {"a note"};
  r.seconds = 12.0;
  return r;
}

TEST(QualityReport, TableHasAColumnPerSetARowPerMeasureAndDashesForWhatDoesNotApply) {
  const std::string table = QualityTable(Result());
  for (const char* text : {"real songs", "shuffled", "database", "default", "(control)", "12.35",
                           "85.1%", "25.0%", "1.0%", "1.1e+16", "10.50", "0.750", "19000 m/s^3",
                           "note: a note", "wall time 12.0 s", "DB"}) {
    EXPECT_NE(table.find(text), std::string::npos) << text << "\n" << table;
  }
  // The control has no stretch: its cell is a dash, as is the database's FID.
  const std::size_t row = table.find("stretch in [0.8, 1.25]");
  ASSERT_NE(row, std::string::npos);
  const std::string line = table.substr(row, table.find('\n', row) - row);
  EXPECT_NE(line.find("85.1%"), std::string::npos) << line;
  EXPECT_EQ(std::count(line.begin(), line.end(), '-'), 2) << line;
}

TEST(QualityReport, JsonHasEveryMeasureAndNullWhereItDoesNotApply) {
  const nlohmann::json j = QualityJson(Result());
  ASSERT_EQ(j["sets"].size(), 2u);
  const nlohmann::json& generated = j["sets"][0];
  EXPECT_EQ(generated["set"], "real songs");
  EXPECT_EQ(generated["method"], "default");
  EXPECT_DOUBLE_EQ(generated["fid_k_corrected"].get<double>(), 12.345);
  EXPECT_TRUE(generated["fid_k_published"].is_null());
  EXPECT_EQ(generated["junctions"], 900);
  EXPECT_TRUE(j["sets"][1]["stretch_in_range_share"].is_null());
  EXPECT_TRUE(j["sets"][1]["junctions"].is_null());
  EXPECT_EQ(j["database"]["dances"], 40);
  EXPECT_DOUBLE_EQ(j["database"]["jerk_p99"].get<double>(), 19000.0);
  EXPECT_EQ(j["notes"][0], "a note");
  EXPECT_DOUBLE_EQ(j["seconds"].get<double>(), 12.0);
}

}  // namespace
}  // namespace choreo::bench
