#include "engine/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace apprentice::engine {

std::string FormatBytes(size_t bytes) {
  char buf[48];
  if (bytes >= (size_t{1} << 20) && bytes % (size_t{1} << 20) == 0)
    std::snprintf(buf, sizeof buf, "%zu MiB", bytes >> 20);
  else if (bytes >= (size_t{1} << 20))
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1 << 20));
  else if (bytes >= 1024)
    std::snprintf(buf, sizeof buf, "%.1f KiB", static_cast<double>(bytes) / 1024);
  else
    std::snprintf(buf, sizeof buf, "%zu bytes", bytes);
  return buf;
}

Result<std::string> ReadFileBounded(const std::string& path, size_t max_bytes) {
  const std::string name = SanitizeUtf8(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Error{name + ": cannot open (" + std::strerror(errno) + ")"};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    return Error{name + ": cannot read (" + reason + ")"};
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    return Error{name + ": is a directory, not a file"};
  }
  const std::string limit = FormatBytes(max_bytes);
  if (S_ISREG(st.st_mode) && static_cast<unsigned long long>(st.st_size) > max_bytes) {
    ::close(fd);
    return Error{name + ": the file is " + FormatBytes(static_cast<size_t>(st.st_size)) +
                 ", larger than the limit of " + limit + " (docs/file-formats.md, Limits)"};
  }
  // a device or a pipe (/dev/zero) has no size: read at most one byte past the limit
  std::string text;
  if (S_ISREG(st.st_mode)) text.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  while (true) {
    const size_t want = std::min(sizeof buf, max_bytes + 1 - text.size());
    const ssize_t n = ::read(fd, buf, want);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      return Error{name + ": read error (" + reason + ")"};
    }
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
    if (text.size() > max_bytes) {
      ::close(fd);
      return Error{name + ": " + (S_ISREG(st.st_mode) ? "the file grew past" : "not a regular file, and longer than") +
                   " the limit of " + limit + " (docs/file-formats.md, Limits)"};
    }
  }
  ::close(fd);
  return text;
}

Status WriteFileAtomic(const std::string& path, std::string_view contents) {
  const std::string name = SanitizeUtf8(path);
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  if (base.empty()) return Error{name + ": not a file name (ends with '/')"};
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return Error{name + ": is a directory"};
  // mkstemp makes the name unique (two writers of one file never share a temporary file)
  std::string tmpl = dir + "/." + base + ".XXXXXX";
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0)
    return Error{name + ": cannot create a temporary file in " + SanitizeUtf8(dir) + " (" + std::strerror(errno) + ")"};
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    ::unlink(tmpl.c_str());
    return Error{name + ": " + what + " (" + reason + "); the old file, if any, is unchanged"};
  };
  const char* data = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("write failed");
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) return fail("fsync failed");
  // mkstemp creates 0600; saved documents are ordinary files
  ::fchmod(fd, 0644);
  if (::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmpl.c_str());
    return Error{name + ": close failed (" + reason + "); the old file, if any, is unchanged"};
  }
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmpl.c_str());
    return Error{name + ": cannot replace the file (" + reason + "); the old file, if any, is unchanged"};
  }
  return Status::Ok();
}

std::string SanitizeUtf8(std::string_view s) {
  static constexpr const char* kReplacement = "\xEF\xBF\xBD";  // U+FFFD
  std::string out;
  out.reserve(s.size());
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t') || c == 0x7f) out += kReplacement;
      else out += static_cast<char>(c);
      ++i;
      continue;
    }
    // the length and the allowed range of the second byte (RFC 3629, table 3-7 of Unicode)
    size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c == 0xE0) len = 3, lo = 0xA0;
    else if (c >= 0xE1 && c <= 0xEC) len = 3;
    else if (c == 0xED) len = 3, hi = 0x9F;  // no surrogates
    else if (c >= 0xEE && c <= 0xEF) len = 3;
    else if (c == 0xF0) len = 4, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3) len = 4;
    else if (c == 0xF4) len = 4, hi = 0x8F;
    bool ok = len > 0 && i + len <= s.size();
    for (size_t k = 1; ok && k < len; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      ok = k == 1 ? (b >= lo && b <= hi) : (b >= 0x80 && b <= 0xBF);
    }
    if (ok) {
      out.append(s.substr(i, len));
      i += len;
    } else {
      out += kReplacement;
      ++i;
    }
  }
  return out;
}

}  // namespace apprentice::engine
