// The iteration-records CSV (engine/learners/results_io.h): header, exact round trip of values,
// empty cells, RFC 4180 quoting, the atomic save.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/learners/results_io.h"

namespace apprentice::learners {
namespace {

// RFC 4180 reader for the test: rows of fields, quotes undone
std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') field += '"', ++i;
      else if (c == '"') quoted = false;
      else field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field), field.clear();
    } else if (c == '\n') {
      row.push_back(field), field.clear();
      rows.push_back(row), row.clear();
    } else {
      field += c;
    }
    any = true;
  }
  EXPECT_TRUE(!any || text.back() == '\n') << "the last line ends with a line feed";
  return rows;
}

std::shared_ptr<const IterationRecord> Record(int i, Eigen::VectorXd w, Eigen::VectorXd mu, Eigen::VectorXd mu_bar,
                                              std::vector<std::pair<std::string, double>> extras) {
  auto r = std::make_shared<IterationRecord>();
  r->iteration = i;
  r->weights = std::move(w);
  r->mu = std::move(mu);
  r->mu_bar = std::move(mu_bar);
  r->objective_name = "margin";
  r->objective = 0.1 * (3 - i) + 1.0 / 3.0;
  r->extras = std::move(extras);
  r->seconds = 1e-7 * (i + 1);
  r->converged = i == 2;
  return r;
}

const std::vector<std::string> kFeatures = {"macro:0,0", "lane \"left\"", "speed"};

TEST(IterationRecordsCsv, EmptyHistoryGivesTheHeaderOnly) {
  const std::string csv = IterationRecordsCsv(kFeatures, Eigen::Vector3d(1, 2, 3), {});
  EXPECT_EQ(csv,
            "iteration,objective_name,objective,mu_distance,seconds,converged,"
            "\"w_macro:0,0\",\"w_lane \"\"left\"\"\",w_speed,"
            "\"mu_macro:0,0\",\"mu_lane \"\"left\"\"\",mu_speed,"
            "\"mu_bar_macro:0,0\",\"mu_bar_lane \"\"left\"\"\",mu_bar_speed\n");
  const auto rows = ParseCsv(csv);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0][6], "w_macro:0,0");
  EXPECT_EQ(rows[0][7], "w_lane \"left\"");
}

TEST(IterationRecordsCsv, ValuesRoundTripExactlyAndMissingOnesAreEmpty) {
  const Eigen::Vector3d mu_e(0.5, 0.25, 1.0 / 7.0);
  std::vector<std::shared_ptr<const IterationRecord>> history = {
      // iteration 0: no weights yet, only one extra
      Record(0, Eigen::VectorXd(), Eigen::Vector3d(0.1, M_PI, -1e-300), Eigen::VectorXd(), {{"mix_distance", 0.3}}),
      // iteration 1: a new extra appears first; no μ̄
      Record(1, Eigen::Vector3d(1.0 / 3.0, -2.0, 6.02214076e23), Eigen::Vector3d(0.2, 0.3, 0.4), Eigen::VectorXd(),
             {{"c", 0.7071067811865476}, {"mix_distance", 0.2}}),
      // iteration 2: converged, stopped before planning (no μ)
      Record(2, Eigen::Vector3d(0, 0, 1), Eigen::VectorXd(), Eigen::Vector3d(0.45, 0.2, 0.15), {{"c", 0.5}}),
  };
  const auto rows = ParseCsv(IterationRecordsCsv(kFeatures, mu_e, history));
  ASSERT_EQ(rows.size(), 4u);
  const auto& header = rows[0];
  ASSERT_EQ(header.size(), 6u + 2u + 9u);
  EXPECT_EQ(header[6], "mix_distance");  // first seen in iteration 0
  EXPECT_EQ(header[7], "c");
  EXPECT_EQ(header[8], "w_macro:0,0");
  EXPECT_EQ(header[11], "mu_macro:0,0");
  EXPECT_EQ(header[16], "mu_bar_speed");
  for (size_t i = 1; i < rows.size(); ++i) ASSERT_EQ(rows[i].size(), header.size()) << i;
  const auto number = [](const std::string& s) { return std::strtod(s.c_str(), nullptr); };
  for (size_t i = 0; i < history.size(); ++i) {
    const auto& row = rows[i + 1];
    const IterationRecord& r = *history[i];
    SCOPED_TRACE(i);
    EXPECT_EQ(row[0], std::to_string(i));
    EXPECT_EQ(row[1], "margin");
    EXPECT_EQ(number(row[2]), r.objective);  // bit-exact
    EXPECT_EQ(number(row[4]), r.seconds);
    EXPECT_EQ(row[5], i == 2 ? "1" : "0");
  }
  // ‖μ_E − μ_i‖₂ where there is a μ_i, exactly as computed in double
  EXPECT_EQ(number(rows[1][3]), (mu_e - history[0]->mu).norm());
  EXPECT_EQ(number(rows[2][3]), (mu_e - history[1]->mu).norm());
  EXPECT_EQ(rows[3][3], "");
  // extras: empty where a record lacks one
  EXPECT_EQ(number(rows[1][6]), 0.3);
  EXPECT_EQ(rows[1][7], "");
  EXPECT_EQ(number(rows[2][7]), 0.7071067811865476);
  EXPECT_EQ(rows[3][6], "");
  // vectors: exact values, empty cells where a record has none
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(rows[1][8 + f], "");                                   // no w(0)
    EXPECT_EQ(number(rows[2][8 + f]), history[1]->weights[f]);
    EXPECT_EQ(number(rows[1][11 + f]), history[0]->mu[f]);
    EXPECT_EQ(rows[3][11 + f], "");                                  // no μ(2)
    EXPECT_EQ(rows[1][14 + f], "");                                  // no μ̄ in 0 and 1
    EXPECT_EQ(rows[2][14 + f], "");
    EXPECT_EQ(number(rows[3][14 + f]), history[2]->mu_bar[f]);
  }
  EXPECT_EQ(rows[1][13], "-1e-300");      // shortest round-trip text
  EXPECT_EQ(rows[2][8], "0.3333333333333333");
}

TEST(IterationRecordsCsv, SavesAtomicallyAndReportsUnwritablePaths) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("apprentice-csv-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "records.csv").string();
  std::vector<std::shared_ptr<const IterationRecord>> history = {
      Record(0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.1, 0.2, 0.3), {})};
  ASSERT_TRUE(SaveIterationRecordsCsv(path, kFeatures, Eigen::Vector3d(0, 0, 0), history).ok());
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), IterationRecordsCsv(kFeatures, Eigen::Vector3d(0, 0, 0), history));
  // nothing but the file is left in the folder (the temporary file was renamed)
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  const Status bad = SaveIterationRecordsCsv((dir / "no-such-folder" / "r.csv").string(), kFeatures, {}, history);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("no-such-folder"), std::string::npos) << bad.error().message;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace apprentice::learners
