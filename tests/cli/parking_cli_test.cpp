// `apprentice parking-check` on bad input: each problem is one line naming the element and what is
// wrong, exit 1; a good lot and its demonstrations pass.

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kLots = std::string(APPRENTICE_ASSETS_DIR) + "/parking_lot/";

class ParkingCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "apprentice-parking-cli-XXXXXX").string();
    dir_ = mkdtemp(tmpl.data());
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // runs the executable; returns the exit code and fills stderr
  int Run(const std::string& args, std::string* err) const {
    const std::string err_path = Path("stderr.txt");
    const std::string cmd = std::string(APPRENTICE_EXE) + " " + args + " >/dev/null 2>" + err_path + " </dev/null";
    const int status = std::system(cmd.c_str());
    std::ifstream in(err_path);
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  static Json Read(const std::string& path) {
    std::ifstream in(path);
    return Json::parse(in);
  }
  std::string Write(const std::string& name, const Json& j) const {
    std::ofstream(Path(name)) << j.dump(1);
    return Path(name);
  }

  // exit 1 and one line containing `what`
  void ExpectOneLineError(const std::string& args, const std::string& what) const {
    std::string err;
    EXPECT_EQ(Run(args, &err), 1) << args << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find(what), std::string::npos) << err;
  }

  fs::path dir_;
};

TEST_F(ParkingCli, GoodLotAndDemonstrationsPass) {
  std::string err;
  EXPECT_EQ(Run("parking-check --lot " + kLots + "training.json --demos " + kLots + "demos-nice.json", &err), 0)
      << err;
}

TEST_F(ParkingCli, GoalInsideAnObstacle) {
  Json lot = Read(kLots + "training.json");
  lot["lot"]["goals"][0]["pose"] = {20.0, 15.0, 0.0};  // on the island
  ExpectOneLineError("parking-check --lot " + Write("goal.json", lot), "goal 0 \"north-6\" at (20.00, 15.00) is inside obstacle");
}

TEST_F(ParkingCli, EmptyLot) {
  Json lot = Read(kLots + "training.json");
  lot["lot"]["boundary"] = {{0, 0}, {20, 0}, {40, 0}};
  ExpectOneLineError("parking-check --lot " + Write("empty.json", lot), "the lot is empty: its boundary encloses no area");
}

TEST_F(ParkingCli, UnreachableGoal) {
  Json lot = Read(kLots + "training.json");
  // a barrier across the north spot's open end
  lot["lot"]["obstacles"].push_back(
      {{"kind", "barrier"}, {"box", {{"center", {21.8, 24.5}}, {"heading", 0.0}, {"length", 6.0}, {"width", 0.4}}}});
  ExpectOneLineError("parking-check --lot " + Write("walled.json", lot), "goal 0 \"north-6\": the goal is unreachable");
}

TEST_F(ParkingCli, DemonstrationLeavesTheLotOrCollides) {
  Json demos = Read(kLots + "demos-sloppy.json");
  Json off = demos;
  off["demonstrations"][0]["samples"][5][1] = 0.5;  // x: the car half off the west edge
  off["demonstrations"][0]["samples"][5][2] = 15.0;
  off["demonstrations"][0]["samples"][5][3] = 1.5707963267948966;
  ExpectOneLineError("parking-check --lot " + kLots + "training.json --demos " + Write("off.json", off),
                     "demonstration 0 (sloppy, goal 0): sample 5 at t = 0.50 s, car at (0.50, 15.00) leaves the lot");
  Json hit = demos;
  hit["demonstrations"][1]["samples"][7][1] = 20.0;  // on the island
  hit["demonstrations"][1]["samples"][7][2] = 15.0;
  ExpectOneLineError("parking-check --lot " + kLots + "training.json --demos " + Write("hit.json", hit),
                     "demonstration 1 (sloppy, goal 1): sample 7 at t = 0.70 s, car at (20.00, 15.00) collides: the car "
                     "overlaps obstacle");
}

}  // namespace
