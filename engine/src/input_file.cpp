// read_input_file(): see trocar/input_file.h.
#include "trocar/input_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>

namespace trocar {

std::string format_bytes(std::size_t bytes) {
  char buf[48];
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0)
    std::snprintf(buf, sizeof buf, "%zu MiB", bytes >> 20);
  else if (bytes >= (std::size_t{1} << 10) && bytes % (std::size_t{1} << 10) == 0)
    std::snprintf(buf, sizeof buf, "%zu KiB", bytes >> 10);
  else
    std::snprintf(buf, sizeof buf, "%zu bytes", bytes);
  return buf;
}

Result<std::size_t> check_input_file(const std::string& path, std::size_t max_bytes, const char* what) {
  struct stat st {};
  if (path.empty()) return make_error(std::string(what), "no file name given");
  if (::stat(path.c_str(), &st) != 0) {
    const int e = errno;
    if (e == ENOENT || e == ENOTDIR) return make_error(path, std::string(what) + " not found");
    return make_error(path, std::string("cannot open the ") + what + " (" + std::strerror(e) + ")");
  }
  if (S_ISDIR(st.st_mode)) return make_error(path, std::string(what) + " is a folder, not a file");
  if (!S_ISREG(st.st_mode))
    return make_error(path, std::string(what) + " is not a regular file (a device, pipe or socket is refused)");
  if (st.st_size < 0 || static_cast<unsigned long long>(st.st_size) > max_bytes)
    return make_error(path, std::string(what) + " is too large (" +
                                format_bytes(static_cast<std::size_t>(st.st_size)) + "; the limit is " +
                                format_bytes(max_bytes) + ")");
  return static_cast<std::size_t>(st.st_size);
}

Result<std::string> read_input_file(const std::string& path, std::size_t max_bytes, const char* what) {
  auto size = check_input_file(path, max_bytes, what);
  if (!size.ok()) return size.error();
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return make_error(path, std::string("cannot open the ") + what + " (" + std::strerror(errno) + ")");
  std::string out;
  try {
    out.reserve(size.value());
    char buf[65536];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
      if (out.size() + n > max_bytes) {
        std::fclose(f);
        return make_error(path, std::string(what) + " grew past the limit of " + format_bytes(max_bytes) +
                                    " while it was read");
      }
      out.append(buf, n);
    }
  } catch (const std::bad_alloc&) {
    std::fclose(f);
    return make_error(path, std::string("not enough memory to read the ") + what);
  }
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) return make_error(path, std::string("cannot read the ") + what);
  return out;
}

}  // namespace trocar
