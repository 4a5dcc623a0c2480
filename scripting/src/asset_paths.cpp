// resolve_asset_path(): see asset_paths.h.
#include "asset_paths.h"

#include <filesystem>

#include "trocar/input_file.h"

namespace trocar::lua::detail {

namespace {

namespace fs = std::filesystem;

// `p` (canonical) lies in `root` (canonical) or below
bool inside(const fs::path& p, const fs::path& root) {
  if (root.empty()) return false;
  auto r = root.begin();
  auto q = p.begin();
  for (; r != root.end(); ++r, ++q) {
    if (r->empty() && std::next(r) == root.end()) break;  // trailing separator
    if (q == p.end() || *q != *r) return false;
  }
  return true;
}

fs::path canonical_or_empty(const std::string& dir) {
  if (dir.empty()) return {};
  std::error_code ec;
  fs::path c = fs::canonical(dir, ec);
  return ec ? fs::path() : c;
}

}  // namespace

Result<std::string> resolve_asset_path(const std::string& rel, const std::string& base,
                                       const std::string& scenario_dir, const std::string& data_root,
                                       std::size_t max_bytes, const char* what) {
  const std::string w(what);
  if (rel.empty()) return make_error(w, "the path is empty");
  if (rel.find('\0') != std::string::npos) return make_error(w, "the path contains a NUL byte");
  const fs::path r(rel);
  if (r.is_absolute() || r.has_root_name() || r.has_root_directory())
    return make_error(w, "'" + rel + "' is an absolute path; asset paths are relative and stay inside "
                         "the scenario's folder or the data folder (see --data DIR)");
  for (const fs::path& part : r)
    if (part == "..")
      return make_error(w, "'" + rel + "' leaves its folder ('..'); asset paths stay inside the "
                           "scenario's folder or the data folder (see --data DIR)");
  const fs::path full = (base.empty() ? fs::path(".") : fs::path(base)) / r;
  std::error_code ec;
  if (!fs::exists(full, ec)) return make_error("", w + " '" + rel + "' not found");
  const fs::path real = fs::canonical(full, ec);
  if (ec) return make_error(full.generic_string(), "cannot resolve the " + w + " path");
  const fs::path roots[] = {canonical_or_empty(scenario_dir.empty() ? "." : scenario_dir),
                            canonical_or_empty(data_root)};
  bool ok = false;
  for (const fs::path& root : roots) ok = ok || inside(real, root);
  if (!ok)
    return make_error(full.generic_string(), w + " leads outside the scenario's folder and the data "
                                             "folder (a symbolic link?); refused");
  auto size = check_input_file(real.string(), max_bytes, what);
  if (!size.ok()) return make_error(full.generic_string(), size.error().message());
  return full.generic_string();
}

}  // namespace trocar::lua::detail
