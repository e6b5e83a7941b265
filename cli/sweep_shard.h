#pragma once
// Sweeps split into shards (`--shard K/N`) and their merge (`apprentice merge`; docs/sweeps.md).
//
// A sweep is a loop over independent items (the worlds of `reproduce abbeel-ng`). Shard K of N
// runs the items i with i mod N = K − 1 (round-robin: the later items of a sweep are often cheaper,
// so contiguous blocks would load the first shards most), writes its rows and a manifest
// `shard.json` (which sweep, which items), and `apprentice merge` checks the manifests and writes
// what the unsharded run writes. Nothing here schedules: GNU parallel or a Slurm job array does.

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "engine/json_io.h"
#include "tasks/batch/command.h"

namespace apprentice::cli {

struct ShardSpec {
  int k = 1, n = 1;  ///< 1 ≤ k ≤ n
  bool Owns(int item) const { return item % n == k - 1; }
  std::vector<int> Items(int item_count) const;  ///< the items of [0, item_count) this shard runs
  std::string Text() const { return std::to_string(k) + "/" + std::to_string(n); }
};

/// "K/N" → ShardSpec; anything else throws a usage error (exit 2):
/// "--shard: expected K/N with 1 ≤ K ≤ N, got '3/2'".
ShardSpec ParseShard(const std::string& text);

constexpr const char* kShardManifest = "shard.json";

/// Writes DIR/shard.json atomically: format apprentice.shard, the sweep's identity (`command` and
/// its resolved `arguments`, without --shard and --out), the item count, K/N, the items run, the
/// files written, this build's version and the shard's wall time.
void WriteShardManifest(const std::string& dir, const std::string& command, const engine::Json& arguments,
                        int item_count, const ShardSpec& shard, const std::vector<std::string>& files,
                        double seconds);

/// One shard's folder and its checked manifest.
struct ShardInput {
  std::string dir;
  std::string command;
  engine::Json arguments;
  int item_count = 0;
  ShardSpec shard;
  std::vector<int> items;
  double seconds = 0.0;
  bool Owns(int item) const { return shard.Owns(item); }
};

/// Reads every DIR/shard.json and checks that they describe one sweep: the same command, arguments,
/// item count, N and version, every K from 1 to N exactly once, each listing exactly its items.
/// Throws CommandError naming the file and what is wrong. Returns the shards ordered by K.
std::vector<ShardInput> LoadShards(const std::vector<std::string>& dirs);

/// A comma-separated file read back for a merge: the header, then each data row's fields with the
/// line number it came from (for messages "FILE:LINE: ...").
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  struct Row {
    int line = 0;
    std::vector<std::string> fields;
  };
  std::vector<Row> rows;
  /// Reads `path` and checks its header equals `expected_header` (comma-joined) and every row has
  /// as many fields.
  static CsvTable Read(const std::string& path, const std::string& expected_header);
  double Number(const Row& row, size_t column) const;  ///< throws "FILE:LINE: ... not a number"
  int Integer(const Row& row, size_t column) const;
};

/// Shortest text that reads back to the same double (std::to_chars), so merged rows are exact.
std::string ExactNumber(double value);

/// A merger: reads the shards' rows (every shard already checked by LoadShards) and writes the
/// unsharded run's files to `out_dir`.
using SweepMerger = void (*)(const std::vector<ShardInput>& shards, const std::string& out_dir, std::ostream& out,
                             std::ostream& err);

/// Adds `apprentice merge`, which dispatches on the manifests' command to `mergers`.
void AddMergeCommand(std::map<std::string, tasks::batch::Command>& commands,
                     std::map<std::string, SweepMerger> mergers);

}  // namespace apprentice::cli
