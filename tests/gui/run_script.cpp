#include "run_script.h"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace apprentice::gui::testing {

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

RunResult RunScript(const std::string& script, const std::string& name, const std::string& prefix,
                    const std::string& mode, const std::string& size) {
  RunResult r;
  r.out = (fs::path(APPRENTICE_TEST_OUT) / name).string();
  fs::remove_all(r.out);
  fs::create_directories(r.out);
  const std::string err = r.out + "/stderr.txt";
  const std::string file = script.starts_with('/') ? script : std::string(APPRENTICE_TEST_SCRIPTS) + "/" + script;
  const std::string cmd = "cd '" + r.out + "' && " + prefix + "'" + std::string(APPRENTICE_EXE) + "' " + mode +
                          " --script '" + file + "' --out '" + r.out +
                          "' --size " + size + " 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.stderr_text = Slurp(err);
  if (fs::exists(r.out + "/report.json")) r.report = nlohmann::json::parse(Slurp(r.out + "/report.json"), nullptr, false);
  return r;
}

}  // namespace apprentice::gui::testing
