// --shard K/N, the shard manifest and `apprentice merge` (cli/sweep_shard.h, docs/sweeps.md).

#include "cli/sweep_shard.h"

#include <charconv>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "engine/file_io.h"

namespace apprentice::cli {
namespace {

using engine::Json;
using tasks::batch::CommandError;

// the version `apprentice --version` prints (cli/commands.cpp kVersionText); shards of different
// builds may differ in their numbers, so a merge refuses to mix them
constexpr const char* kVersion = "0.1.0";
constexpr int kMaxShards = 100'000;

bool ParsePositive(const std::string& text, int& value) {
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc{} && end == text.data() + text.size() && value >= 1;
}

std::string Join(const std::vector<int>& items) {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i) s += (i ? "," : "") + std::to_string(items[i]);
  return s.empty() ? "none" : s;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// the first argument whose value differs, as "size: 8 in A, 16 in B"
std::string FirstDifference(const Json& a, const Json& b, const std::string& a_name, const std::string& b_name) {
  for (const auto& [key, value] : a.items())
    if (!b.contains(key) || b[key] != value)
      return key + ": " + engine::DumpJson(value) + " in " + a_name + ", " +
             (b.contains(key) ? engine::DumpJson(b[key]) : std::string("absent")) + " in " + b_name;
  for (const auto& [key, value] : b.items())
    if (!a.contains(key)) return key + ": absent in " + a_name + ", " + engine::DumpJson(value) + " in " + b_name;
  return "";
}

ShardInput LoadShard(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / kShardManifest).string();
  ShardInput s;
  s.dir = dir;
  const Status st = engine::LoadJsonDocument(path, [&](const engine::JsonCursor& root) {
    engine::CheckHeader(root, "apprentice.shard", 1);
    const engine::JsonCursor sweep = root["sweep"];
    s.command = sweep["command"].String();
    s.arguments = sweep["arguments"].raw();
    if (!s.arguments.is_object()) sweep["arguments"].Fail("an object");
    if (root["apprentice"].String() != kVersion)
      root["apprentice"].Fail(std::string("version ") + kVersion + " (the version of this apprentice; re-run the shard)");
    s.item_count = static_cast<int>(root["item_count"].Int(0, 100'000'000));
    s.shard.n = static_cast<int>(root["shard"]["n"].Int(1, kMaxShards));
    s.shard.k = static_cast<int>(root["shard"]["k"].Int(1, s.shard.n));
    const engine::JsonCursor items = root["items"];
    for (size_t i = 0; i < items.ArraySizeAtMost(100'000'000, "items"); ++i)
      s.items.push_back(static_cast<int>(items.At(i).Int(0, s.item_count - 1)));
    s.seconds = root["seconds"].Number(0.0, 1e12);
  });
  if (!st) {
    std::error_code ec;
    const std::string hint = std::filesystem::exists(path, ec) ? ""
                             : " (is " + dir + " the --out folder of a `--shard K/N` run?)";
    throw CommandError{st.error().message + hint};
  }
  return s;
}

int Merge(const std::map<std::string, SweepMerger>& mergers, const tasks::batch::Args& a, std::ostream& out,
          std::ostream& err) {
  const std::vector<std::string>& dirs = a.Positional();
  if (dirs.empty()) throw CommandError{"merge needs the shards' folders: apprentice merge --out DIR SHARD_DIR...", 2};
  const std::string out_dir = a.Get("out");
  std::error_code ec;
  for (const std::string& d : dirs)
    if (std::filesystem::equivalent(d, out_dir, ec))
      throw CommandError{"--out " + out_dir + " is one of the shard folders; merge into a folder of its own", 2};
  const std::vector<ShardInput> shards = LoadShards(dirs);
  const auto merger = mergers.find(shards.front().command);
  if (merger == mergers.end())
    throw CommandError{shards.front().dir + "/" + kShardManifest + ": no merge for the sweep \"" +
                       shards.front().command + "\""};
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw CommandError{out_dir + ": cannot create the folder (" + ec.message() + ")"};
  err << "merge: " << shards.size() << " shards of \"" << shards.front().command << "\", "
      << shards.front().item_count << " items\n";
  merger->second(shards, out_dir, out, err);
  return 0;
}

}  // namespace

std::vector<int> ShardSpec::Items(int item_count) const {
  std::vector<int> items;
  for (int i = k - 1; i < item_count; i += n) items.push_back(i);
  return items;
}

ShardSpec ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  ShardSpec s;
  if (slash == std::string::npos || !ParsePositive(text.substr(0, slash), s.k) ||
      !ParsePositive(text.substr(slash + 1), s.n) || s.k > s.n)
    throw CommandError{"--shard: expected K/N with 1 ≤ K ≤ N, got '" + text + "'", 2};
  if (s.n > kMaxShards)
    throw CommandError{"--shard: at most " + std::to_string(kMaxShards) + " shards, got '" + text + "'", 2};
  return s;
}

void WriteShardManifest(const std::string& dir, const std::string& command, const Json& arguments, int item_count,
                        const ShardSpec& shard, const std::vector<std::string>& files, double seconds) {
  const Json manifest{{"format", "apprentice.shard"},
                      {"version", 1},
                      {"sweep", {{"command", command}, {"arguments", arguments}}},
                      {"apprentice", kVersion},
                      {"item_count", item_count},
                      {"shard", {{"k", shard.k}, {"n", shard.n}, {"assignment", "round-robin: item i where i mod n = k - 1"}}},
                      {"items", shard.Items(item_count)},
                      {"files", files},
                      {"seconds", seconds}};
  tasks::batch::Check(engine::SaveJson((std::filesystem::path(dir) / kShardManifest).string(), manifest));
}

std::vector<ShardInput> LoadShards(const std::vector<std::string>& dirs) {
  std::vector<ShardInput> shards;
  for (const std::string& d : dirs) shards.push_back(LoadShard(d));
  const ShardInput& first = shards.front();
  const std::string first_name = first.dir + "/" + kShardManifest;
  std::map<int, const ShardInput*> by_k;
  for (const ShardInput& s : shards) {
    const std::string name = s.dir + "/" + kShardManifest;
    if (s.command != first.command)
      throw CommandError{name + ": a different sweep (\"" + s.command + "\", but \"" + first.command + "\" in " +
                         first_name + ")"};
    if (const std::string diff = FirstDifference(first.arguments, s.arguments, first_name, name); !diff.empty())
      throw CommandError{name + ": a different sweep from " + first_name + " (" + diff + ")"};
    if (s.item_count != first.item_count || s.shard.n != first.shard.n)
      throw CommandError{name + ": shard " + s.shard.Text() + " of " + std::to_string(s.item_count) + " items, but " +
                         first_name + " is shard " + first.shard.Text() + " of " + std::to_string(first.item_count)};
    if (s.items != s.shard.Items(s.item_count))
      throw CommandError{name + ": lists the items " + Join(s.items) + ", but shard " + s.shard.Text() + " of " +
                         std::to_string(s.item_count) + " items runs " + Join(s.shard.Items(s.item_count))};
    if (const auto [it, added] = by_k.emplace(s.shard.k, &s); !added)
      throw CommandError{"shard " + s.shard.Text() + " given twice: " + it->second->dir + "/" + kShardManifest +
                         " and " + name};
  }
  std::vector<int> missing;
  for (int k = 1; k <= first.shard.n; ++k)
    if (!by_k.count(k)) missing.push_back(k);
  if (!missing.empty()) {
    std::string list;
    for (int k : missing) list += (list.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(first.shard.n);
    throw CommandError{"shard" + std::string(missing.size() > 1 ? "s " : " ") + list + " missing (" +
                       std::to_string(shards.size()) + " of " + std::to_string(first.shard.n) + " given)"};
  }
  std::vector<ShardInput> ordered;
  for (const auto& [k, s] : by_k) ordered.push_back(*s);
  return ordered;
}

CsvTable CsvTable::Read(const std::string& path, const std::string& expected_header) {
  CsvTable t;
  t.path = path;
  const std::string text = tasks::batch::Unwrap(engine::ReadFileBounded(path));
  std::stringstream ss(text);
  std::string line;
  if (!std::getline(ss, line) || line != expected_header)
    throw CommandError{path + ":1: expected the header \"" + expected_header + "\""};
  t.header = SplitCsvLine(line);
  for (int n = 2; std::getline(ss, line); ++n) {
    if (line.empty()) continue;
    Row row{n, SplitCsvLine(line)};
    if (row.fields.size() != t.header.size())
      throw CommandError{path + ":" + std::to_string(n) + ": " + std::to_string(row.fields.size()) + " fields, expected " +
                         std::to_string(t.header.size())};
    t.rows.push_back(std::move(row));
  }
  return t;
}

double CsvTable::Number(const Row& row, size_t column) const {
  const std::string& f = row.fields.at(column);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || ec != std::errc{} || end != f.data() + f.size())
    throw CommandError{path + ":" + std::to_string(row.line) + ": " + header[column] + " \"" + engine::SanitizeUtf8(f) +
                       "\" is not a number"};
  return v;
}

int CsvTable::Integer(const Row& row, size_t column) const {
  const std::string& f = row.fields.at(column);
  int v = 0;
  const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || ec != std::errc{} || end != f.data() + f.size() || v < 0)
    throw CommandError{path + ":" + std::to_string(row.line) + ": " + header[column] + " \"" + engine::SanitizeUtf8(f) +
                       "\" is not a non-negative integer"};
  return v;
}

std::string ExactNumber(double value) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return ec == std::errc{} ? std::string(buf, end) : "nan";
}

void AddMergeCommand(std::map<std::string, tasks::batch::Command>& commands,
                     std::map<std::string, SweepMerger> mergers) {
  commands.emplace(
      "merge",
      tasks::batch::Command{
          tasks::batch::CommandSpec(
              "apprentice merge --out DIR SHARD_DIR...",
              "Combines the folders of a sweep's shards (each the --out of a run with --shard K/N) into DIR, "
              "with the same files and rows the unsharded run writes; the means and figures are computed "
              "again from the merged rows. Refuses shards of different sweeps, a missing or repeated shard, "
              "and rows outside a shard's items, naming the file. Sweeps: reproduce abbeel-ng (docs/sweeps.md).",
              {{"out", "DIR", "folder for the merged results (not one of the shards)", "", true}}),
          [mergers = std::move(mergers)](const tasks::batch::Args& a, std::ostream& out, std::ostream& err) {
            return Merge(mergers, a, out, err);
          }});
}

}  // namespace apprentice::cli
