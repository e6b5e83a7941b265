// The general script commands (gui/script_commands.cpp) against docs/workbench.md's command list:
// every command of the table is documented, every documented general command is in the table;
// and a few of the table's argument checks on the real commands (no App: the handlers never run).

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "gui/script.h"
#include "tasks/gridworld/session.h"
#include "tasks/parking_lot/session.h"
#include "tasks/terrain/session.h"

namespace apprentice::gui {
namespace {

using Words = std::vector<std::string>;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first cells of the command table under `heading` in `doc_file` (docs/workbench.md's
// "## Script format" unless told).
std::vector<std::string> DocumentedRows(const std::string& doc_file = "docs/workbench.md",
                                        const std::string& heading = "## Script format") {
  const std::string doc = ReadFile(std::string(APPRENTICE_SOURCE_DIR) + "/" + doc_file);
  std::istringstream in(doc);
  std::string line;
  bool section = false, table = false;
  std::vector<std::string> cells;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) section = line == heading;
    if (!section) continue;
    if (line.rfind("| command |", 0) == 0) {
      table = true;
      continue;
    }
    if (!table) continue;
    if (line.rfind("|", 0) != 0) break;
    if (line.rfind("|---", 0) == 0) continue;
    // the first cell ends at the first "|" that is not escaped as "\|"
    std::string cell;
    for (size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') cell += '|', ++i;
      else if (line[i] == '|') break;
      else cell += line[i];
    }
    cells.push_back(cell);
  }
  return cells;
}

// Each `code span` of a first cell as the literal words it starts with, alternatives expanded:
// "`overlay arrows|demos on|off`" gives {overlay arrows on}, {overlay demos on}, …, and
// "`drag POS0 [SPACE] …`" gives {drag}. Literals are lower-case words; the first placeholder
// (upper case), bracket or quote ends them.
std::vector<Words> DocumentedCommands(const std::vector<std::string>& rows = DocumentedRows()) {
  std::vector<Words> out;
  const std::regex span("`([^`]*)`");
  const std::regex literal("[a-z][a-z0-9-]*");
  for (const std::string& cell : rows) {
    for (auto it = std::sregex_iterator(cell.begin(), cell.end(), span); it != std::sregex_iterator(); ++it) {
      std::istringstream words((*it)[1].str());
      std::vector<Words> prefixes{{}};
      std::string word;
      while (words >> word) {
        std::vector<std::string> alternatives;
        std::stringstream parts(word);
        std::string part;
        bool all_literal = true;
        while (std::getline(parts, part, '|')) {
          alternatives.push_back(part);
          all_literal = all_literal && std::regex_match(part, literal);
        }
        if (!all_literal || alternatives.empty()) break;
        std::vector<Words> next;
        for (const Words& p : prefixes)
          for (const std::string& a : alternatives) {
            Words w = p;
            w.push_back(a);
            next.push_back(w);
          }
        prefixes = next;
      }
      for (const Words& p : prefixes)
        if (!p.empty()) out.push_back(p);
    }
  }
  return out;
}

std::string Join(const Words& w) {
  std::string s;
  for (const std::string& x : w) s += (s.empty() ? "" : " ") + x;
  return s;
}

// The table command a documented line names: its longest-prefix command, provided the literal words
// after the name are values its arguments accept ("overlay terrain" is `overlay` with FILL terrain).
const tasks::CommandSpec* Resolve(const tasks::CommandTable& table, const Words& documented) {
  size_t used = 0;
  const tasks::CommandSpec* spec = table.Find(documented, &used);
  if (!spec) return nullptr;
  for (size_t i = used, a = 0; i < documented.size() && a < spec->args.size(); ++i, ++a) {
    const tasks::ArgSpec& arg = spec->args[a];
    if (arg.kind == tasks::ArgKind::kChoice || arg.kind == tasks::ArgKind::kOnOff)
      if (!arg.Accepts(documented[i])) return nullptr;
  }
  return spec;
}

// the general table and the gridworld's (its commands are listed in the same table of the docs)
TEST(ScriptCommands, EveryTableCommandIsDocumentedAndEveryDocumentedOneExists) {
  const tasks::CommandTable table = ScriptCommandTable(nullptr);
  const tasks::CommandTable grid = tasks::gridworld::GridworldCommandTable(nullptr);
  const std::vector<Words> documented = DocumentedCommands();
  ASSERT_GT(documented.size(), 40u) << "docs/workbench.md's \"Script format\" table was not found";
  std::set<const tasks::CommandSpec*> covered;
  std::string not_in_table;
  for (const Words& d : documented) {
    const tasks::CommandSpec* spec = Resolve(table, d);
    if (!spec) spec = Resolve(grid, d);
    if (spec) covered.insert(spec);
    else not_in_table += "\n  " + Join(d);
  }
  std::string not_documented;
  for (const tasks::CommandTable* t : {&table, &grid})
    for (const tasks::CommandSpec& spec : t->Specs())
      if (!covered.count(&spec)) not_documented += "\n  " + spec.Usage();
  EXPECT_TRUE(not_in_table.empty()) << "documented in docs/workbench.md but not a script command:" << not_in_table;
  EXPECT_TRUE(not_documented.empty()) << "script commands missing from docs/workbench.md's command list:" << not_documented;
}

// A task's own commands against its page's command table: both ways, as for the general ones.
void ExpectTableMatchesDocs(const tasks::CommandTable& table, const std::string& doc_file, const std::string& heading) {
  const std::vector<Words> documented = DocumentedCommands(DocumentedRows(doc_file, heading));
  ASSERT_GT(documented.size(), 15u) << doc_file << "'s \"" << heading << "\" table was not found";
  std::set<const tasks::CommandSpec*> covered;
  std::string not_in_table, not_documented;
  for (const Words& d : documented) {
    if (const tasks::CommandSpec* spec = Resolve(table, d)) covered.insert(spec);
    else not_in_table += "\n  " + Join(d);
  }
  for (const tasks::CommandSpec& spec : table.Specs())
    if (!covered.count(&spec)) not_documented += "\n  " + spec.Usage();
  EXPECT_TRUE(not_in_table.empty()) << "documented in " << doc_file << " but not a command:" << not_in_table;
  EXPECT_TRUE(not_documented.empty()) << "commands missing from " << doc_file << ":" << not_documented;
}

TEST(ScriptCommands, EveryParkingCommandIsDocumentedAndEveryDocumentedOneExists) {
  tasks::parking::ParkingTask parking;
  ExpectTableMatchesDocs(*parking.Commands(), "docs/workbench-parking.md", "## Script commands");
}

TEST(ScriptCommands, EveryTerrainCommandIsDocumentedAndEveryDocumentedOneExists) {
  tasks::terrain::TerrainTask terrain;
  ExpectTableMatchesDocs(*terrain.Commands(), "docs/workbench-terrain.md", "## Script commands");
}

TEST(ScriptCommands, TerrainArgumentsAreCheckedBeforeAnyHandlerRuns) {
  tasks::terrain::TerrainTask terrain;
  const tasks::CommandTable& table = *terrain.Commands();
  auto error = [&](const Words& w) {
    Result<tasks::CommandArgs> args = table.Parse(w);
    return args ? std::string("(ok)") : args.error().message;
  };
  EXPECT_EQ(error({"terrain", "label-cell", "1e300", "2"}),
            "terrain label-cell: I must be an integer in [-1000000, 1000000], got \"1e300\"");
  EXPECT_EQ(error({"terrain", "skip", "2000000000"}), "terrain skip: N must be an integer in [1, 100000], got \"2000000000\"");
  EXPECT_EQ(error({"terrain", "cross", "sideways"}), "terrain cross: expected one of learned, flat, got \"sideways\"");
  // settings in any order, each against its range
  EXPECT_TRUE(table.Dispatch({"terrain", "brush", "strength", "0.05", "radius", "0.3"}));
  EXPECT_EQ(table.Dispatch({"terrain", "brush", "radius", "7"}).error().message,
            "terrain brush: radius must be a number in [0.02, 1], got \"7\"");
  EXPECT_EQ(table.Dispatch({"terrain", "primitive", "count", "1e300"}).error().message,
            "terrain primitive: count must be an integer in [1, 400], got \"1e300\"");
  EXPECT_EQ(table.Dispatch({"terrain", "brush", "width", "1"}).error().message, "terrain brush: no setting \"width\"");
}

TEST(ScriptCommands, ParkingArgumentsAreCheckedBeforeAnyHandlerRuns) {
  tasks::parking::ParkingTask parking;
  const tasks::CommandTable& table = *parking.Commands();
  auto error = [&](const Words& w) {
    Result<tasks::CommandArgs> args = table.Parse(w);
    return args ? std::string("(ok)") : args.error().message;
  };
  EXPECT_EQ(error({"parking", "tool", "x"}), "parking tool: expected one of select, car, island, lane, start, goal, got \"x\"");
  EXPECT_EQ(error({"parking", "rotate", "1e999"}), "parking rotate: DEG must be a number, got \"1e999\"");
  EXPECT_EQ(error({"parking", "wait-plan", "-1"}), "parking wait-plan: SECONDS must be a number > 0, got \"-1\"");
  EXPECT_EQ(error({"parking", "tool"}).rfind("parking tool: ", 0), 0u) << error({"parking", "tool"});
  EXPECT_EQ(error({"parking", "two-way", "on"}), "(ok)");
  // the handler's own checks: no demonstration 1e300, not undefined behaviour
  EXPECT_EQ(table.Dispatch({"parking", "demo", "select", "1e300"}).error().message,
            "parking demo: no demonstration 1e300 (1..0)");
  EXPECT_FALSE(table.Dispatch({"parking", "gear", "reverse"}));
}

std::string ParseError(const Words& w) {
  const tasks::CommandTable table = ScriptCommandTable(nullptr);
  Result<tasks::CommandArgs> args = table.Parse(w);
  return args ? "(ok)" : args.error().message;
}

// the gridworld's commands (tasks/gridworld/session_commands.cpp)
std::string GridParseError(const Words& w) {
  const tasks::CommandTable table = tasks::gridworld::GridworldCommandTable(nullptr);
  Result<tasks::CommandArgs> args = table.Parse(w);
  return args ? "(ok)" : args.error().message;
}

TEST(ScriptCommands, ArgumentsAreCheckedBeforeAnyHandlerRuns) {
  EXPECT_EQ(ParseError({"no-such-command", "1", "2"}), "unknown command \"no-such-command\" (see docs/workbench.md)");
  EXPECT_EQ(GridParseError({"tool", "x"}),
            "tool: expected one of demo, brush, rect, fill, start, goal, pan, rectangle, demonstrate, got \"x\"");
  EXPECT_EQ(ParseError({"drag", "cell", "0", "0", "cell", "3", "0", "steps", "2000000000"}),
            "drag: steps must be an integer in [1, 100000], got \"2000000000\"");
  EXPECT_EQ(ParseError({"frames", "1e300"}), "frames: N must be an integer in [0, 100000], got \"1e300\"");
  EXPECT_EQ(ParseError({"font-scale", "9"}), "font-scale: X must be a number in [0.5, 3], got \"9\"");
  EXPECT_EQ(ParseError({"teach", "maybe"}), "teach: expected on or off, got \"maybe\"");
  EXPECT_EQ(ParseError({"click", "cell", "1"}),
            "click: missing Y (usage: click screen|world|cell X Y [left|right|middle])");
  EXPECT_EQ(ParseError({"open", "bogus", "x"}).rfind("open: expected one of preset, scenario, demos, got \"bogus\"", 0), 0u);
  EXPECT_EQ(ParseError({"drag", "cell", "0", "0", "cell", "3", "0", "right", "steps", "4"}), "(ok)");
  EXPECT_EQ(ParseError({"drag", "world", "30", "40", "120", "60"}), "(ok)");
  EXPECT_EQ(GridParseError({"overlay", "heatmap"}), "(ok)");
  EXPECT_EQ(ParseError({"wait", "converged"}), "(ok)");
  EXPECT_EQ(ParseError({"learner", "maxent", "epsilon=1e-4"}), "(ok)");
}

TEST(ScriptCommands, HelpListsAUsagePerCommand) {
  const tasks::CommandTable table = ScriptCommandTable(nullptr);
  const std::string help = table.Help();
  EXPECT_NE(help.find("\ncommands  —  "), std::string::npos) << help;
  EXPECT_NE(help.find("\ndrag screen|world|cell X0 Y0 [screen|world|cell] X1 Y1 [left|right|middle] [steps N]  —  "),
            std::string::npos)
      << help;
  EXPECT_NE(help.find("\nwait converged [SECONDS]  —  "), std::string::npos) << help;
}

}  // namespace
}  // namespace apprentice::gui
