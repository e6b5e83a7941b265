#pragma once
// `expect json PATH OP VALUE` (docs/workbench.md): one value of the script's report, found by a
// dotted path, compared with a value written in the script. No App and no GL, so unit tests
// drive it directly.

#include <string>

#include "engine/json_io.h"
#include "engine/result.h"

namespace apprentice::gui {

/// The value at `path` in `root`: object keys and array indices (from 0) separated by dots
/// ("learner.run.iterations.0.objective"); a last segment "count()" is the size of an array,
/// object or string ("demonstrations.count()"; not "#", which starts a script comment). Fails
/// naming the first segment that is not there.
Result<engine::Json> JsonAtPath(const engine::Json& root, const std::string& path);

/// Fails unless `actual OP expected` holds, with a message quoting both. OP: == != < <= > >=, or
/// "contains" (a substring of a string, an element of an array). `expected` is read as JSON where
/// it parses (42, 1e-3, true, null, "text", [1,2]), else as a bare string (finished).
/// Numbers compare as numbers; == and != of other values compare the JSON values.
Status CompareJson(const engine::Json& actual, const std::string& op, const std::string& expected);

}  // namespace apprentice::gui
