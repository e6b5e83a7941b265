#include "engine/imitation/dataset.h"

#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "engine/imitation/policy_parts.h"
#include "engine/json_io.h"

namespace apprentice::imitation {
namespace {

using engine::Json;
using engine::JsonCursor;
using engine::JsonFormatError;

constexpr const char* kFormat = "apprentice-dataset";
constexpr int kVersion = 1;
// A JSON data set is parsed whole; past this size the binary format is the one to use.
constexpr uintmax_t kMaxJsonBytes = uintmax_t{512} << 20;
constexpr uintmax_t kMaxBinaryBytes = uintmax_t{8} << 30;
constexpr size_t kMaxHeaderBytes = size_t{16} << 20;
constexpr int kMaxNames = 1 << 16;

constexpr std::array kActors{Actor::kRobot, Actor::kExpert, Actor::kPerson};
constexpr std::array kReasons{Reason::kNone,  Reason::kDemonstration, Reason::kMixture,     Reason::kPersonTookOver,
                              Reason::kNovel, Reason::kRisky,         Reason::kDiscrepancy, Reason::kUnsafe};

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// ---- JSON pieces ----

Json ActionJson(const Action& a, const ActionSpace& space) {
  if (space.Discrete()) return a.index < 0 ? Json(nullptr) : Json(a.index);
  if (a.value.size() == 0) return Json(nullptr);
  return detail::VectorJson(a.value);
}

// `optional`: null reads as "no action" (index −1, empty value), for `acted`.
Action LoadAction(const JsonCursor& json, const ActionSpace& space, bool optional) {
  Action a;
  if (optional && json.raw().is_null()) return a;
  if (space.Discrete()) a.index = static_cast<int>(json.Int(0, space.discrete - 1));
  else a.value = detail::LoadVector(json, space.Dimensions());
  return a;
}

Json HeaderJson(const Dataset& data) {
  Json root;
  root["format"] = kFormat;
  root["version"] = kVersion;
  root["actions"] = detail::ActionSpaceJson(data.actions);
  root["observation_names"] = data.observation_names;
  return root;
}

std::vector<std::string> LoadNames(const JsonCursor& json) {
  const size_t n = json.ArraySize();
  if (n > static_cast<size_t>(kMaxNames)) json.Fail("at most " + std::to_string(kMaxNames) + " names");
  std::vector<std::string> names;
  names.reserve(n);
  for (size_t i = 0; i < n; ++i) names.push_back(json.At(i).String());
  return names;
}

void LoadHeader(const JsonCursor& root, Dataset* out) {
  engine::CheckHeader(root, kFormat, kVersion);
  out->actions = detail::LoadActionSpace(root["actions"]);
  out->observation_names = LoadNames(root["observation_names"]);
}

Sample LoadSample(const JsonCursor& s, const Dataset& data) {
  Sample sample;
  sample.observation = detail::LoadVector(s["observation"], static_cast<int>(data.observation_names.size()));
  sample.action = LoadAction(s["action"], data.actions, false);
  if (auto acted = s.Find("acted")) sample.acted = LoadAction(*acted, data.actions, true);
  if (auto actor = s.Find("actor")) {
    Result<Actor> a = ParseActor(actor->String());
    if (!a) throw JsonFormatError{actor->pointer(), a.error().message};
    sample.actor = *a;
  }
  if (auto reason = s.Find("reason")) {
    Result<Reason> r = ParseReason(reason->String());
    if (!r) throw JsonFormatError{reason->pointer(), r.error().message};
    sample.reason = *r;
  }
  constexpr int64_t kMaxInt = std::numeric_limits<int32_t>::max();
  if (auto e = s.Find("episode")) sample.episode = static_cast<int>(e->Int(0, kMaxInt));
  if (auto t = s.Find("step")) sample.step = static_cast<int>(t->Int(0, kMaxInt));
  if (auto p = s.Find("position")) sample.position = detail::LoadVector(*p, 2);
  return sample;
}

// ---- binary body: one record of doubles per sample ----
// observation (d) | action (A) | acted (A; NaN = none) | actor | reason | episode | step | x | y
// with A = 1 (the index) for a discrete space, else the number of components.

int RecordLength(const Dataset& data) {
  return static_cast<int>(data.observation_names.size()) + 2 * data.actions.Dimensions() + 6;
}

void AppendLittleEndian(double x, std::string* out) {
  uint64_t bits = std::bit_cast<uint64_t>(x);
  if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap64(bits);
  char bytes[8];
  std::memcpy(bytes, &bits, 8);
  out->append(bytes, 8);
}

double ReadLittleEndian(const char* bytes) {
  uint64_t bits;
  std::memcpy(&bits, bytes, 8);
  if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap64(bits);
  return std::bit_cast<double>(bits);
}

void AppendAction(const Action& a, const ActionSpace& space, std::string* out) {
  const double none = std::numeric_limits<double>::quiet_NaN();
  if (space.Discrete()) {
    AppendLittleEndian(a.index < 0 ? none : a.index, out);
  } else {
    for (int i = 0; i < space.Dimensions(); ++i) AppendLittleEndian(a.value.size() == 0 ? none : a.value[i], out);
  }
}

std::string BinaryBody(const Dataset& data) {
  std::string body;
  body.reserve(static_cast<size_t>(data.size()) * RecordLength(data) * 8);
  for (const Sample& s : data.samples) {
    for (double x : s.observation) AppendLittleEndian(x, &body);
    AppendAction(s.action, data.actions, &body);
    AppendAction(s.acted, data.actions, &body);
    AppendLittleEndian(static_cast<double>(s.actor), &body);
    AppendLittleEndian(static_cast<double>(s.reason), &body);
    AppendLittleEndian(s.episode, &body);
    AppendLittleEndian(s.step, &body);
    AppendLittleEndian(s.position.x(), &body);
    AppendLittleEndian(s.position.y(), &body);
  }
  return body;
}

// Reads the body's records; `where` names the file for messages.
Status ReadBinaryBody(const std::string& where, const char* body, int64_t count, Dataset* data) {
  const int d = static_cast<int>(data->observation_names.size());
  const int dims = data->actions.Dimensions();
  const int record = RecordLength(*data);
  auto fail = [&](int64_t i, const std::string& what) {
    return Error{where + ": sample " + std::to_string(i) + " (byte " +
                 std::to_string(static_cast<int64_t>(i) * record * 8) + " of the body): " + what};
  };
  auto integer_in = [](double x, double lo, double hi) { return std::isfinite(x) && x == std::floor(x) && x >= lo && x <= hi; };
  data->samples.resize(static_cast<size_t>(count));
  for (int64_t i = 0; i < count; ++i) {
    const char* p = body + static_cast<size_t>(i) * record * 8;
    auto next = [&p] {
      const double x = ReadLittleEndian(p);
      p += 8;
      return x;
    };
    Sample& s = data->samples[static_cast<size_t>(i)];
    s.observation.resize(d);
    for (int j = 0; j < d; ++j) {
      s.observation[j] = next();
      if (!std::isfinite(s.observation[j])) return fail(i, "observation component " + std::to_string(j) + " is not finite");
    }
    for (int which = 0; which < 2; ++which) {
      Action& a = which == 0 ? s.action : s.acted;
      const char* name = which == 0 ? "action" : "acted";
      if (data->actions.Discrete()) {
        const double x = next();
        if (which == 1 && std::isnan(x)) continue;
        if (!integer_in(x, 0, data->actions.discrete - 1))
          return fail(i, std::string(name) + " is not an action index in [0, " +
                             std::to_string(data->actions.discrete - 1) + "]");
        a.index = static_cast<int>(x);
      } else {
        Eigen::VectorXd v(dims);
        for (int j = 0; j < dims; ++j) v[j] = next();
        if (which == 1 && v.array().isNaN().all()) continue;
        if (!v.allFinite()) return fail(i, std::string(name) + " has a component that is not finite");
        a.value = std::move(v);
      }
    }
    const double actor = next(), reason = next(), episode = next(), step = next();
    if (!integer_in(actor, 0, kActors.size() - 1)) return fail(i, "actor code is not in [0, 2]");
    if (!integer_in(reason, 0, kReasons.size() - 1)) return fail(i, "reason code is not in [0, 7]");
    const double kMaxInt = std::numeric_limits<int32_t>::max();
    if (!integer_in(episode, 0, kMaxInt)) return fail(i, "episode is not a non-negative integer");
    if (!integer_in(step, 0, kMaxInt)) return fail(i, "step is not a non-negative integer");
    s.actor = kActors[static_cast<size_t>(actor)];
    s.reason = kReasons[static_cast<size_t>(reason)];
    s.episode = static_cast<int>(episode);
    s.step = static_cast<int>(step);
    s.position.x() = next();
    s.position.y() = next();
    if (!s.position.allFinite()) return fail(i, "position is not finite");
  }
  return Status::Ok();
}

Result<Dataset> LoadBinary(const std::string& path, uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open (" + std::strerror(errno) + ")"};
  // the header is the first line; it is bounded, so a file without a newline is refused early
  std::string header;
  for (char c; in.get(c);) {
    if (c == '\n') break;
    header += c;
    if (header.size() > kMaxHeaderBytes)
      return Error{path + ": the JSON header line is longer than " + std::to_string(kMaxHeaderBytes >> 20) +
                   " MiB; is this an Apprentice binary data set?"};
  }
  if (!in) return Error{path + ": ends inside the JSON header line (expected the header, a newline, then the body)"};
  Dataset data;
  int64_t count = 0;
  Status parsed = engine::LoadJsonText(header, path + " (header line)", [&](const JsonCursor& root) {
    LoadHeader(root, &data);
    const std::string encoding = root["encoding"].String();
    if (encoding != "float64-le")
      throw JsonFormatError{root["encoding"].pointer(), "expected \"float64-le\", got \"" + encoding + "\""};
    count = root["sample_count"].Int(0, detail::kMaxStoredSamples);
    if (static_cast<int>(data.observation_names.size()) > detail::kMaxObservationSize)
      root["observation_names"].Fail("at most " + std::to_string(detail::kMaxObservationSize) + " names");
  });
  if (!parsed) return parsed.error();
  const uintmax_t body_bytes = file_size - header.size() - 1;
  const uintmax_t expected = static_cast<uintmax_t>(count) * RecordLength(data) * 8;
  if (body_bytes != expected)
    return Error{path + ": the body has " + std::to_string(body_bytes) + " bytes; the header's sample_count " +
                 std::to_string(count) + " × " + std::to_string(RecordLength(data)) + " doubles needs " +
                 std::to_string(expected)};
  std::string body(static_cast<size_t>(body_bytes), '\0');
  if (!in.read(body.data(), static_cast<std::streamsize>(body.size())))
    return Error{path + ": read error in the body"};
  if (Status s = ReadBinaryBody(path, body.data(), count, &data); !s) return s.error();
  return data;
}

}  // namespace

const char* ActorName(Actor actor) {
  switch (actor) {
    case Actor::kRobot: return "robot";
    case Actor::kExpert: return "expert";
    case Actor::kPerson: return "person";
  }
  return "robot";
}

const char* ReasonName(Reason reason) {
  switch (reason) {
    case Reason::kNone: return "none";
    case Reason::kDemonstration: return "demonstration";
    case Reason::kMixture: return "mixture";
    case Reason::kPersonTookOver: return "person-took-over";
    case Reason::kNovel: return "novel";
    case Reason::kRisky: return "risky";
    case Reason::kDiscrepancy: return "discrepancy";
    case Reason::kUnsafe: return "unsafe";
  }
  return "none";
}

Result<Actor> ParseActor(const std::string& text) {
  for (Actor a : kActors)
    if (text == ActorName(a)) return a;
  return Error{"unknown actor \"" + text + "\" (expected robot, expert or person)"};
}

Result<Reason> ParseReason(const std::string& text) {
  std::string known;
  for (Reason r : kReasons) {
    if (text == ReasonName(r)) return r;
    known += (known.empty() ? "" : ", ") + std::string(ReasonName(r));
  }
  return Error{"unknown reason \"" + text + "\" (expected one of " + known + ")"};
}

Eigen::MatrixXd Dataset::Observations() const {
  const int d = static_cast<int>(observation_names.size());
  Eigen::MatrixXd rows(size(), d);
  for (int i = 0; i < size(); ++i) rows.row(i) = samples[static_cast<size_t>(i)].observation.transpose();
  return rows;
}

Status Dataset::Append(const Dataset& other) {
  const bool same_space = actions.discrete == other.actions.discrete && actions.names == other.actions.names &&
                          actions.low == other.actions.low && actions.high == other.actions.high;
  if (!same_space) return Error{"cannot append a data set with a different action space"};
  if (observation_names != other.observation_names)
    return Error{"cannot append a data set with different observations (" +
                 std::to_string(other.observation_names.size()) + " named components, expected " +
                 std::to_string(observation_names.size()) + ")"};
  samples.insert(samples.end(), other.samples.begin(), other.samples.end());
  return Status::Ok();
}

Eigen::VectorXd ActionVector(const Action& action, const ActionSpace& space) {
  if (!space.Discrete()) return action.value;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(space.discrete);
  if (action.index >= 0 && action.index < space.discrete) v[action.index] = 1.0;
  return v;
}

double ActionDistanceSquared(const Action& a, const Action& b, const ActionSpace& space) {
  if (space.Discrete()) return a.index == b.index ? 0.0 : 2.0;
  return (a.value - b.value).squaredNorm();
}

Status SaveDataset(const Dataset& data, const std::string& path) {
  const int d = static_cast<int>(data.observation_names.size());
  for (int i = 0; i < data.size(); ++i)
    if (data.samples[static_cast<size_t>(i)].observation.size() != d)
      return Error{path + ": not saved: sample " + std::to_string(i) + " has " +
                   std::to_string(data.samples[static_cast<size_t>(i)].observation.size()) +
                   " observation components, the data set names " + std::to_string(d)};
  if (EndsWith(path, ".bin")) {
    Json header = HeaderJson(data);
    header["encoding"] = "float64-le";
    header["sample_count"] = data.size();
    header["record"] = "observation, action, acted (NaN: none), actor, reason, episode, step, x, y";
    header["actors"] = Json::array();
    for (Actor a : kActors) header["actors"].push_back(ActorName(a));
    header["reasons"] = Json::array();
    for (Reason r : kReasons) header["reasons"].push_back(ReasonName(r));
    return engine::WriteFileAtomic(path, engine::DumpJson(header) + "\n" + BinaryBody(data));
  }
  Json root = HeaderJson(data);
  Json samples = Json::array();
  for (const Sample& s : data.samples) {
    Json j;
    j["observation"] = detail::VectorJson(s.observation);
    j["action"] = ActionJson(s.action, data.actions);
    j["acted"] = ActionJson(s.acted, data.actions);
    j["actor"] = ActorName(s.actor);
    j["reason"] = ReasonName(s.reason);
    j["episode"] = s.episode;
    j["step"] = s.step;
    j["position"] = detail::VectorJson(s.position);
    samples.push_back(std::move(j));
  }
  root["samples"] = std::move(samples);
  return engine::SaveJson(path, root);
}

Result<Dataset> LoadDataset(const std::string& path) {
  std::error_code ec;
  const uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) return Error{path + ": cannot open (" + ec.message() + ")"};
  if (EndsWith(path, ".bin")) {
    if (bytes > kMaxBinaryBytes)
      return Error{path + ": " + std::to_string(bytes >> 20) + " MiB is more than the " +
                   std::to_string(kMaxBinaryBytes >> 30) + " GiB a data set may have"};
    return LoadBinary(path, bytes);
  }
  if (bytes > kMaxJsonBytes)
    return Error{path + ": " + std::to_string(bytes >> 20) + " MiB is more than a JSON data set may have (" +
                 std::to_string(kMaxJsonBytes >> 20) + " MiB); save large data sets as .bin"};
  Dataset data;
  Status s = engine::LoadJsonDocument(path, [&](const JsonCursor& root) {
    LoadHeader(root, &data);
    if (static_cast<int>(data.observation_names.size()) > detail::kMaxObservationSize)
      root["observation_names"].Fail("at most " + std::to_string(detail::kMaxObservationSize) + " names");
    const JsonCursor samples = root["samples"];
    const size_t n = samples.ArraySize();
    if (n > static_cast<size_t>(detail::kMaxStoredSamples))
      samples.Fail("at most " + std::to_string(detail::kMaxStoredSamples) + " samples");
    data.samples.reserve(n);
    for (size_t i = 0; i < n; ++i) data.samples.push_back(LoadSample(samples.At(i), data));
  });
  if (!s) return s.error();
  return data;
}

}  // namespace apprentice::imitation
