#pragma once
// Shared by the harnesses: the fuzzer's bytes as a file the loader opens by path (so the bounded
// reader, engine::ReadFileBounded, is fuzzed too) and a check that a failure is one clean message.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/file_io.h"
#include "engine/result.h"

namespace apprentice::fuzz {

/// A per-process file in /dev/shm (else /tmp) rewritten with each input.
inline const std::string& InputPath(const char* extension) {
  static const std::string path = [&] {
    const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    return std::string(dir) + "/apprentice-fuzz-" + std::to_string(getpid()) + extension;
  }();
  return path;
}

inline const std::string& WriteInput(const uint8_t* data, size_t size, const char* extension) {
  const std::string& path = InputPath(extension);
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

/// Every loader failure is one line naming the input, in valid UTF-8 (issue 19).
inline void CheckMessage(const Error& e) {
  if (e.message.empty() || e.message.find('\n') != std::string::npos) std::abort();
  if (engine::SanitizeUtf8(e.message) != e.message) std::abort();
}

}  // namespace apprentice::fuzz
