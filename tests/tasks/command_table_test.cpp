// tasks/command_table.h: arity, types, ranges, choices, subcommands, unknown commands, the
// integer cast of huge numbers, path resolution, dispatch and the help it renders.

#include "tasks/command_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace apprentice::tasks {
namespace {

using Words = std::vector<std::string>;

// a small table in the shape of the workbench's: remembers what the last handler saw
struct Fixture {
  CommandTable table;
  std::string ran;
  std::vector<std::string> seen;

  Fixture() {
    auto record = [this](const std::string& name) {
      return [this, name](const CommandArgs&) {
        ran = name;
        return Status::Ok();
      };
    };
    table.Add({"tool", {ArgSpec::Choice("NAME", {"pan", "brush", "rect"})}, "choose a tool", record("tool")});
    table.Add({"drag",
               {ArgSpec::Number("X"), ArgSpec::Number("Y"), ArgSpec::Choice("BUTTON", {"left", "right"}).Optional("left"),
                ArgSpec::Int("N", 1, 100000).Keyword("steps")},
               "drag to X Y",
               [this](const CommandArgs& a) {
                 ran = "drag";
                 seen = {std::to_string(a.Int("steps")), a.Word("BUTTON"), a.Has("steps") ? "steps" : "no-steps",
                         a.Has("BUTTON") ? "button" : "no-button"};
                 return Status::Ok();
               }});
    table.Add({"font-scale", {ArgSpec::Number("X", 0.5, 3)}, "text size", record("font-scale")});
    table.Add({"zoom", {ArgSpec::Positive("FACTOR")}, "zoom", record("zoom")});
    table.Add({"help", {ArgSpec::OnOff()}, "the overlay",
               [this](const CommandArgs& a) {
                 ran = a.On("on|off") ? "help-on" : "help-off";
                 return Status::Ok();
               }});
    table.Add({"wait converged", {ArgSpec::Positive("SECONDS").Optional("120")}, "wait",
               [this](const CommandArgs& a) {
                 ran = "wait converged " + std::to_string(static_cast<int>(a.Number("SECONDS")));
                 return Status::Ok();
               }});
    table.Add({"wait plan", {}, "wait for the plan", record("wait plan")});
    table.Add({"learn", {ArgSpec::Int("N", 1, 100000)}, "N iterations", record("learn")});
    table.Add({"learn run", {}, "run", record("learn run")});
    table.Add({"open scenario", {ArgSpec::PathIn()}, "open",
               [this](const CommandArgs& a) {
                 ran = "open " + a.Path("FILE");
                 return Status::Ok();
               }});
    table.Add({"save", {ArgSpec::PathOut()}, "save",
               [this](const CommandArgs& a) {
                 ran = "save " + a.Path("FILE");
                 return Status::Ok();
               }});
    table.Add({"key", {ArgSpec::Rest("NAME")}, "keys",
               [this](const CommandArgs& a) {
                 ran = "key";
                 seen = a.Rest("NAME");
                 return Status::Ok();
               }});
    table.Add({"fail", {}, "always fails", [](const CommandArgs& a) -> Status { return a.Fail("it failed"); }});
  }

  std::string Error(const Words& w) const {
    Status s = table.Dispatch(w);
    return s ? "(ok)" : s.error().message;
  }
};

TEST(CommandTable, DispatchesTheLongestMatchingName) {
  Fixture f;
  ASSERT_TRUE(f.table.Dispatch({"tool", "brush"}));
  EXPECT_EQ(f.ran, "tool");
  ASSERT_TRUE(f.table.Dispatch({"learn", "run"}));
  EXPECT_EQ(f.ran, "learn run");
  ASSERT_TRUE(f.table.Dispatch({"learn", "5"}));
  EXPECT_EQ(f.ran, "learn");
  ASSERT_TRUE(f.table.Dispatch({"wait", "plan"}));
  EXPECT_EQ(f.ran, "wait plan");
  EXPECT_EQ(f.Error({"fail"}), "fail: it failed");
}

TEST(CommandTable, UnknownCommandsAndSubcommands) {
  Fixture f;
  EXPECT_EQ(f.Error({"clik", "1"}), "unknown command \"clik\"");
  f.table.set_unknown_hint(" (see docs/workbench.md)");
  EXPECT_EQ(f.Error({"clik"}), "unknown command \"clik\" (see docs/workbench.md)");
  EXPECT_EQ(f.Error({"wait", "forever"}),
            "wait: expected one of converged, plan, got \"forever\" (usage: wait converged [SECONDS] | wait plan)");
  EXPECT_EQ(f.Error({"wait"}),
            "wait: expected one of converged, plan, got nothing (usage: wait converged [SECONDS] | wait plan)");
  // a bare command beside subcommands names both
  EXPECT_EQ(f.Error({"learn", "bogus"}), "learn: expected run, or N (an integer in [1, 100000]), got \"bogus\"");
}

TEST(CommandTable, ArityErrorsNameTheUsage) {
  Fixture f;
  EXPECT_EQ(f.Error({"tool"}), "tool: missing NAME (usage: tool pan|brush|rect)");
  EXPECT_EQ(f.Error({"tool", "pan", "extra"}), "tool: unexpected \"extra\" (usage: tool pan|brush|rect)");
  EXPECT_EQ(f.Error({"drag", "1"}), "drag: missing Y (usage: drag X Y [left|right] [steps N])");
  EXPECT_EQ(f.Error({"wait", "plan", "now"}),
            "wait plan: unexpected \"now\" (usage: wait converged [SECONDS] | wait plan)");
  EXPECT_EQ(f.Error({"key"}), "key: missing NAME (usage: key NAME …)");
}

TEST(CommandTable, TypesRangesAndChoices) {
  Fixture f;
  EXPECT_EQ(f.Error({"tool", "x"}), "tool: expected one of pan, brush, rect, got \"x\"");
  EXPECT_EQ(f.Error({"font-scale", "4"}), "font-scale: X must be a number in [0.5, 3], got \"4\"");
  EXPECT_EQ(f.Error({"font-scale", "big"}), "font-scale: X must be a number in [0.5, 3], got \"big\"");
  EXPECT_EQ(f.Error({"font-scale", "1.5x"}), "font-scale: X must be a number in [0.5, 3], got \"1.5x\"");
  EXPECT_EQ(f.Error({"font-scale", "nan"}), "font-scale: X must be a number in [0.5, 3], got \"nan\"");
  EXPECT_EQ(f.Error({"font-scale", "0.5"}), "(ok)");
  EXPECT_EQ(f.Error({"font-scale", "3"}), "(ok)");
  EXPECT_EQ(f.Error({"zoom", "0"}), "zoom: FACTOR must be a number > 0, got \"0\"");
  EXPECT_EQ(f.Error({"zoom", "0.001"}), "(ok)");
  EXPECT_EQ(f.Error({"help", "maybe"}), "help: expected on or off, got \"maybe\"");
  ASSERT_TRUE(f.table.Dispatch({"help", "yes"}));
  EXPECT_EQ(f.ran, "help-on");
  ASSERT_TRUE(f.table.Dispatch({"help", "0"}));
  EXPECT_EQ(f.ran, "help-off");
  EXPECT_EQ(f.Error({"learn", "2.5"}), "learn: expected run, or N (an integer in [1, 100000]), got \"2.5\"");
  EXPECT_EQ(f.Error({"learn", "0"}), "learn: expected run, or N (an integer in [1, 100000]), got \"0\"");
}

TEST(CommandTable, HugeNumbersAreRangeCheckedBeforeTheIntegerCast) {
  Fixture f;
  EXPECT_EQ(f.Error({"drag", "1", "2", "steps", "2000000000"}),
            "drag: steps must be an integer in [1, 100000], got \"2000000000\"");
  EXPECT_EQ(f.Error({"drag", "1", "2", "steps", "1e300"}), "drag: steps must be an integer in [1, 100000], got \"1e300\"");
  EXPECT_EQ(f.Error({"drag", "1", "2", "steps", "-1e300"}), "drag: steps must be an integer in [1, 100000], got \"-1e300\"");
  // an integer with no declared range is still bounded by int
  const ArgSpec any = ArgSpec::Int("I");
  EXPECT_FALSE(ParseArg(any, "1e300"));
  EXPECT_FALSE(ParseArg(any, "2147483648"));
  EXPECT_FALSE(ParseArg(any, "-2147483649"));
  Result<ArgValue> max = ParseArg(any, "2147483647");
  ASSERT_TRUE(max);
  EXPECT_EQ(max->integer, 2147483647);
  EXPECT_EQ(ParseArg(any, "1e300").error().message, "I must be an integer, got \"1e300\"");
}

TEST(CommandTable, OptionalChoicesAndKeywordsAreTakenOnlyWhenTheyMatch) {
  Fixture f;
  ASSERT_TRUE(f.table.Dispatch({"drag", "1", "2"}));
  EXPECT_EQ(f.seen, (Words{"0", "left", "no-steps", "no-button"}));
  ASSERT_TRUE(f.table.Dispatch({"drag", "1", "2", "steps", "4"}));
  EXPECT_EQ(f.seen, (Words{"4", "left", "steps", "no-button"}));
  ASSERT_TRUE(f.table.Dispatch({"drag", "1", "2", "right", "steps", "3"}));
  EXPECT_EQ(f.seen, (Words{"3", "right", "steps", "button"}));
  EXPECT_EQ(f.Error({"drag", "1", "2", "middle"}), "drag: unexpected \"middle\" (usage: drag X Y [left|right] [steps N])");
  // defaults are parsed like written words
  ASSERT_TRUE(f.table.Dispatch({"wait", "converged"}));
  EXPECT_EQ(f.ran, "wait converged 120");
  ASSERT_TRUE(f.table.Dispatch({"wait", "converged", "7"}));
  EXPECT_EQ(f.ran, "wait converged 7");
  EXPECT_EQ(f.Error({"wait", "converged", "-1"}), "wait converged: SECONDS must be a number > 0, got \"-1\"");
  // rest of line
  ASSERT_TRUE(f.table.Dispatch({"key", "ctrl+z", "a"}));
  EXPECT_EQ(f.seen, (Words{"ctrl+z", "a"}));
}

TEST(CommandTable, PathsResolveThroughTheCallersFolders) {
  Fixture f;
  const CommandPaths paths{[](const std::string& p) { return "in/" + p; }, [](const std::string& p) { return "out/" + p; }};
  ASSERT_TRUE(f.table.Dispatch({"open", "scenario", "a.json"}, paths));
  EXPECT_EQ(f.ran, "open in/a.json");
  ASSERT_TRUE(f.table.Dispatch({"save", "b.json"}, paths));
  EXPECT_EQ(f.ran, "save out/b.json");
  ASSERT_TRUE(f.table.Dispatch({"save", "c.json"}));  // no resolver: as written
  EXPECT_EQ(f.ran, "save c.json");
}

TEST(CommandTable, HelpHasAUsageLinePerCommand) {
  Fixture f;
  const std::string help = f.table.Help();
  EXPECT_NE(help.find("tool pan|brush|rect  —  choose a tool\n"), std::string::npos) << help;
  EXPECT_NE(help.find("drag X Y [left|right] [steps N]  —  drag to X Y\n"), std::string::npos) << help;
  EXPECT_NE(help.find("wait converged [SECONDS]  —  wait\n"), std::string::npos) << help;
  EXPECT_NE(help.find("help on|off  —  the overlay\n"), std::string::npos) << help;
  EXPECT_NE(help.find("key NAME …  —  keys\n"), std::string::npos) << help;
  EXPECT_EQ(std::count(help.begin(), help.end(), '\n'), static_cast<long>(f.table.Specs().size()));
  const engine::Json json = f.table.HelpJson();
  ASSERT_EQ(json.size(), f.table.Specs().size());
  EXPECT_EQ(json[0]["name"], "tool");
  EXPECT_EQ(json[0]["usage"], "tool pan|brush|rect");
  EXPECT_EQ(json[0]["help"], "choose a tool");
}

TEST(CommandTable, ParseNumberTakesTheWholeWordAndFiniteValuesOnly) {
  EXPECT_EQ(*ParseNumber("1.5"), 1.5);
  EXPECT_EQ(*ParseNumber("-2e3"), -2000);
  EXPECT_FALSE(ParseNumber("1.5x"));
  EXPECT_FALSE(ParseNumber(""));
  EXPECT_FALSE(ParseNumber("inf"));
  EXPECT_FALSE(ParseNumber("1e400"));
  EXPECT_FALSE(ParseNumber("1e-400"));  // underflow is refused too, as std::stod did
  EXPECT_FALSE(ParseNumber(std::string("1\0" "2", 3)));  // a NUL inside a word
  EXPECT_EQ(*ParseNumber("0x10"), 16.0);
  EXPECT_EQ(ParseNumber("x").error().message, "expected a number, got \"x\"");
}

}  // namespace
}  // namespace apprentice::tasks
