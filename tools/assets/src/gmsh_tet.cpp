// Gmsh as a child process (gmsh_tet.h).
#include "trocar/assets/gmsh_tet.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "trocar/surface_check.h"

extern char** environ;

namespace trocar::assets {

namespace {

namespace fs = std::filesystem;

// A private folder under the system temp dir, removed with everything in it on scope exit.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "trocar-tet-XXXXXX").string();
    if (mkdtemp(tmpl.data()) != nullptr) path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

bool write_stl(const SurfaceMesh& s, const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) return false;
  std::fprintf(f.get(), "solid trocar\n");
  for (const Triangle& t : s.triangles) {
    const Vec3& a = s.nodes[static_cast<std::size_t>(t.v[0])];
    const Vec3& b = s.nodes[static_cast<std::size_t>(t.v[1])];
    const Vec3& c = s.nodes[static_cast<std::size_t>(t.v[2])];
    Vec3 n = cross(b - a, c - a);
    const double len = norm(n);
    if (len > 0.0) n /= len;
    std::fprintf(f.get(), "facet normal %.9g %.9g %.9g\n outer loop\n", n.x, n.y, n.z);
    for (const Vec3* p : {&a, &b, &c})
      std::fprintf(f.get(), "  vertex %.9g %.9g %.9g\n", p->x, p->y, p->z);
    std::fprintf(f.get(), " endloop\nendfacet\n");
  }
  std::fprintf(f.get(), "endsolid trocar\n");
  return std::ferror(f.get()) == 0;
}

// the last line of gmsh's log that reports an error, for the message (at most 300 characters)
std::string last_error_line(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find("Error") != std::string::npos) last = line;
  }
  if (last.size() > 300) last = last.substr(0, 300) + "...";
  return last;
}

}  // namespace

Result<TetResult> tetrahedralize(const SurfaceMesh& surface, const std::string& out_path,
                                 const TetOptions& o, const std::string& where) {
  const SurfaceReport report = check_surface(surface);
  if (const std::string problem = solid_problem(report); !problem.empty()) {
    return make_error(where, problem + "; cannot tetrahedralize");
  }
  if (!(o.max_size >= 0.0) || !std::isfinite(o.max_size)) {
    return make_error(where, "tet size must be finite and >= 0, got " + std::to_string(o.max_size));
  }
  TempDir tmp;
  if (tmp.path().empty()) return make_error(where, "cannot create a temporary folder for gmsh");
  const std::string stl = tmp.path() + "/surface.stl";
  const std::string geo = tmp.path() + "/volume.geo";
  const std::string msh = tmp.path() + "/volume.msh";
  const std::string log = tmp.path() + "/gmsh.log";
  if (!write_stl(surface, stl)) return make_error(where, "cannot write the temporary STL");
  {
    std::ofstream g(geo);
    g << "// written by trocar: tetrahedralize a closed STL surface as it is (no remeshing)\n"
      << "Merge \"" << stl << "\";\n"
      << "Surface Loop(1) = {1};\nVolume(1) = {1};\n"
      << "Mesh.Optimize = " << o.optimize << ";\n";
    if (o.max_size > 0.0) g << "Mesh.CharacteristicLengthMax = " << o.max_size << ";\n";
    if (!g) return make_error(where, "cannot write the temporary .geo");
  }
  std::vector<std::string> args{o.gmsh, "-3", geo, "-format", "msh41", "-nt", "1", "-o", msh};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, o.gmsh.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    return make_error(where, "cannot run '" + o.gmsh + "' (is Debian's gmsh package installed?)");
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return make_error(where, "lost the gmsh process");
  }
  const std::string error_line = last_error_line(log);
  std::error_code ec;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::is_regular_file(msh, ec)) {
    return make_error(where, "gmsh failed to tetrahedralize the surface" +
                                 (error_line.empty() ? std::string() : ": " + error_line));
  }
  auto mesh = load_gmsh(msh);
  if (!mesh.ok())
    return make_error(where, "gmsh's output does not read back: " + mesh.error().what);
  if (mesh->tetrahedra.empty()) {
    return make_error(where, "gmsh produced no tetrahedra" +
                                 (error_line.empty() ? std::string() : ": " + error_line));
  }
  TetResult out;
  for (const Tetrahedron& t : mesh->tetrahedra) {
    const Vec3& a = mesh->nodes[static_cast<std::size_t>(t.v[0])];
    out.volume += std::abs(dot(mesh->nodes[static_cast<std::size_t>(t.v[1])] - a,
                               cross(mesh->nodes[static_cast<std::size_t>(t.v[2])] - a,
                                     mesh->nodes[static_cast<std::size_t>(t.v[3])] - a))) /
                  6.0;
  }
  fs::copy_file(msh, out_path, fs::copy_options::overwrite_existing, ec);
  if (ec) return make_error(out_path, "cannot write the volume mesh: " + ec.message());
  out.mesh = std::move(mesh.value());
  return out;
}

}  // namespace trocar::assets
