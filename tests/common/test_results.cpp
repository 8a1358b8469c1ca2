// What a run writes, whatever the run: the trajectory reads back exactly, and metrics.json is
// valid JSON with null (and a note) where a run that ended early could not measure.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "echelon/common/results.hpp"
#include "echelon/common/scenario.hpp"

namespace echelon {
namespace {

namespace fs = std::filesystem;

struct ShortRun : ::testing::Test {
  Scenario sc = load_scenario(std::string(ECHELON_SOURCE_DIR) + "/tests/data/short-circle.yaml");
  std::vector<experiment::TrajectoryRow> rows = experiment::run_in_process(sc.run);
  fs::path dir = fs::temp_directory_path() / ("echelon-results-" + std::to_string(::getpid()));
  void SetUp() override {
    fs::create_directories(dir);
    sc.metrics.window_start_s = sc.metrics.clearance_from_s = 4.0;  // within its 8 s
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string text(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
};

TEST_F(ShortRun, TheTrajectoryReadsBackBitForBit) {
  const std::string path = (dir / "trajectory.csv").string();
  results::write_trajectory(path, rows);
  const auto back = results::read_trajectory(path);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].tick, rows[i].tick);
    EXPECT_EQ(back[i].robot, rows[i].robot);
    EXPECT_EQ(back[i].x_m, rows[i].x_m);
    EXPECT_EQ(back[i].phi_rad, rows[i].phi_rad);
    EXPECT_EQ(back[i].error_m, rows[i].error_m);
    EXPECT_EQ(back[i].tau_r_nm, rows[i].tau_r_nm);
    EXPECT_EQ(back[i].status, rows[i].status);
  }
}

TEST_F(ShortRun, AnAppendedTrajectoryIsTheWrittenOne) {
  {
    results::TrajectoryAppender a((dir / "appended.csv").string(), 4, false);
    for (const auto& r : rows) a.append(r);
    a.flush();
  }
  results::write_trajectory((dir / "written.csv").string(), rows);
  EXPECT_EQ(text(dir / "appended.csv"), text(dir / "written.csv"));
}

TEST_F(ShortRun, AResumedTrajectoryDropsATornLineAndAnIncompleteTick) {
  const fs::path path = dir / "trajectory.csv";
  results::write_trajectory(path.string(), rows);
  // The writer died inside the last tick's rows, in the middle of a line.
  std::string t = text(path);
  const std::size_t cut = t.rfind('\n', t.size() - 2);
  const std::size_t torn = t.rfind('\n', cut - 1) + 20;  // 20 bytes into the last-but-one line
  std::ofstream(path, std::ios::trunc) << t.substr(0, torn);
  std::vector<experiment::TrajectoryRow> kept;
  results::TrajectoryAppender resumed(
      path.string(), 4, true, [&](const experiment::TrajectoryRow& r) { kept.push_back(r); });
  // Ticks are 4 rows each: the torn line's tick had 2 whole rows left, so it goes.
  ASSERT_EQ(kept.size(), rows.size() - 4);
  EXPECT_EQ(resumed.rows(), kept.size());
  EXPECT_EQ(kept.back().tick, rows.back().tick - 1);
  EXPECT_EQ(resumed.next_tick(), rows.back().tick);
  resumed.append(rows.back());
  resumed.flush();
  EXPECT_EQ(kept.size(), rows.size() - 3);
  EXPECT_EQ(results::read_trajectory(path.string()).size(), rows.size() - 3);
}

// The recorder keeps no rows: what it tallies while writing, across a restart (the resumed
// file's rows first, then the new ones), gives the metrics of the rows held in memory.
TEST_F(ShortRun, MetricsTalliedAcrossAResumeEqualThoseOfTheRows) {
  const fs::path path = dir / "trajectory.csv";
  const std::size_t half = rows.size() / 2 / 4 * 4;  // whole ticks
  {
    results::TrajectoryAppender first(path.string(), 4, false);
    for (std::size_t i = 0; i < half; ++i) first.append(rows[i]);
    first.flush();
  }
  experiment::RunTally tally = results::tally_for(sc);
  {
    results::TrajectoryAppender resumed(path.string(), 4, true,
                                        [&](const experiment::TrajectoryRow& r) { tally.add(r); });
    ASSERT_EQ(resumed.next_tick(), rows[half].tick);
    for (std::size_t i = half; i < rows.size(); ++i) resumed.append(rows[i]);
    resumed.flush();
  }
  results::write_metrics((dir / "tallied.json").string(), sc, tally, "in-process");
  results::write_metrics((dir / "from_rows.json").string(), sc, rows, "in-process");
  EXPECT_EQ(text(dir / "tallied.json"), text(dir / "from_rows.json"));
  EXPECT_EQ(tally.rows(), rows.size());
}

TEST_F(ShortRun, AFinishedRunIsComplete) {
  results::write_metrics((dir / "metrics.json").string(), sc, rows, "in-process");
  const YAML::Node m = YAML::LoadFile((dir / "metrics.json").string());
  EXPECT_EQ(m["ended"].as<std::string>(), "finished");
  EXPECT_TRUE(m["complete"].as<bool>());
  EXPECT_EQ(m["notes"].size(), 0u);
  EXPECT_FALSE(fs::exists(dir / "metrics.json.partial"));
}

TEST_F(ShortRun, ARunCutBeforeTheWindowWritesNullsAndSaysWhy) {
  // Interrupted at 2 s, before the 5 s metrics window and the clearance check.
  std::vector<experiment::TrajectoryRow> cut;
  for (const auto& r : rows)
    if (r.t_s < 2.0) cut.push_back(r);
  ASSERT_LT(cut.back().t_s, sc.metrics.window_start_s);
  const fs::path path = dir / "metrics.json";
  results::write_metrics(path.string(), sc, cut, "dds-lockstep", {}, "interrupted");
  const std::string json = text(path);
  EXPECT_EQ(json.find("inf"), std::string::npos) << json;
  EXPECT_EQ(json.find("nan"), std::string::npos) << json;
  const YAML::Node m = YAML::Load(json);  // JSON is YAML: a parse error throws
  EXPECT_EQ(m["ended"].as<std::string>(), "interrupted");
  EXPECT_FALSE(m["complete"].as<bool>());
  EXPECT_FALSE(m["recording"]["complete"].as<bool>());
  EXPECT_TRUE(m["clearance"]["safe"].IsNull());  // not measured is not safe
  for (const auto& r : m["robots"]) EXPECT_TRUE(r["rms_error_after_window_m"].IsNull());
  std::string notes;
  for (const auto& n : m["notes"]) notes += n.as<std::string>() + "\n";
  EXPECT_NE(notes.find("ended early (interrupted)"), std::string::npos) << notes;
  EXPECT_NE(notes.find("no row after the metrics window"), std::string::npos) << notes;
  EXPECT_NE(notes.find("ticks have no rows"), std::string::npos) << notes;
}

TEST_F(ShortRun, AnEmptyRecordingIsStillValidJson) {
  results::write_metrics((dir / "metrics.json").string(), sc, {}, "dds-realtime", {},
                         "simulator lost");
  const YAML::Node m = YAML::LoadFile((dir / "metrics.json").string());
  EXPECT_EQ(m["ended"].as<std::string>(), "simulator lost");
  EXPECT_EQ(m["recording"]["ticks_recorded"].as<int>(), 0);
  EXPECT_EQ(m["robots"].size(), 0u);
}

}  // namespace
}  // namespace echelon
