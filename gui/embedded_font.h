#pragma once
// DejaVu Sans, embedded at build time from fonts-dejavu-core (gui/CMakeLists.txt), so the binary
// runs from any folder and golden images do not depend on the fonts a machine has installed.

#include <cstddef>

namespace apprentice::gui {

/// The TrueType bytes of DejaVuSans.ttf (immutable; any thread).
extern const unsigned char kDejaVuSans[];
/// Their size in bytes.
extern const size_t kDejaVuSansSize;

}  // namespace apprentice::gui
