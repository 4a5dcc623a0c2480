// Gmsh .msh version 4.1 ASCII reader (nodes, 3-node triangles, 4-node tetrahedra).
//
// File layout (Gmsh reference manual, "MSH file format version 4.1"):
//   $MeshFormat / "4.1 0 8" / $EndMeshFormat
//   $Nodes / numEntityBlocks numNodes minNodeTag maxNodeTag
//     per block: entityDim entityTag parametric numNodesInBlock, then that many tag lines, then
//     that many "x y z [u [v]]" lines / $EndNodes
//   $Elements / numEntityBlocks numElements minElementTag maxElementTag
//     per block: entityDim entityTag elementType numElementsInBlock, then one
//     "elementTag nodeTag..." line per element / $EndElements
// The reader is line based so that every error can name its line.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "mesh_common.h"
#include "trocar/input_file.h"
#include "trocar/mesh_builders.h"
#include "trocar/mesh_io.h"

namespace trocar {

namespace {

constexpr int kTriangle = 2;  // Gmsh element type: 3-node triangle
constexpr int kTet = 4;       // Gmsh element type: 4-node tetrahedron
constexpr double kMaxCoordinate = 1e6;  // m; a larger |coordinate| is a unit or scale mistake (and
                                        // its lengths cubed would overflow the volume check)

class Reader {
 public:
  static constexpr std::size_t kMaxTokens = 64;
  Reader(std::string path, std::istream& in) : path_(std::move(path)), in_(in) {}

  /// Next line (without trailing CR), split into whitespace-separated tokens. False at EOF.
  bool next() {
    if (!std::getline(in_, line_)) return false;
    ++line_no_;
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    tokens_.clear();
    std::string_view rest(line_);
    for (;;) {
      const std::size_t b = rest.find_first_not_of(" \t");
      if (b == std::string_view::npos) break;
      rest.remove_prefix(b);
      const std::size_t e = rest.find_first_of(" \t");
      // no line of the format has more than a dozen values: past kMaxTokens the count is only
      // reported as too many (bounded memory for a hostile line)
      if (tokens_.size() > kMaxTokens) break;
      tokens_.push_back(rest.substr(0, e));
      if (e == std::string_view::npos) break;
      rest.remove_prefix(e);
    }
    return true;
  }
  /// Next non-empty line; `context` names what was expected for the EOF message.
  Result<void> next_nonempty(const std::string& context) {
    while (next()) {
      if (!tokens_.empty()) return {};
    }
    return error_eof(context);
  }

  const std::vector<std::string_view>& tokens() const { return tokens_; }
  const std::string& line() const { return line_; }
  int line_no() const { return line_no_; }
  const std::string& path() const { return path_; }

  Error error(const std::string& what) const {
    return make_error(path_ + ":" + std::to_string(line_no_), what);
  }
  Error error_eof(const std::string& context) const {
    return make_error(path_ + ":" + std::to_string(line_no_),
                      "unexpected end of file (" + context + ")");
  }

  /// Parses token i of the current line as an integer / a double; errors name `what`.
  Result<std::int64_t> integer(std::size_t i, const char* what) const {
    std::int64_t v = 0;
    if (i >= tokens_.size()) return error(std::string("missing ") + what);
    const std::string_view t = tokens_[i];
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size()) {
      // the token itself is not quoted: error messages never echo file contents
      return error(std::string("expected an integer ") + what +
                   (ec == std::errc::result_out_of_range ? " (out of the 64-bit range)" : ""));
    }
    return v;
  }
  Result<double> real(std::size_t i, const char* what) const {
    double v = 0.0;
    if (i >= tokens_.size()) return error(std::string("missing ") + what);
    const std::string_view t = tokens_[i];
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size()) {
      return error(std::string("expected a number for ") + what +
                   (ec == std::errc::result_out_of_range ? " (out of the double range)" : ""));
    }
    return v;
  }
  /// Fails unless the current line has exactly `n` tokens.
  Result<void> expect_tokens(std::size_t n, const char* what) const {
    if (tokens_.size() != n) {
      return error(std::string("expected ") + std::to_string(n) + " values (" + what + "), got " +
                   std::to_string(tokens_.size()));
    }
    return {};
  }

 private:
  std::string path_;
  std::istream& in_;
  std::string line_;
  int line_no_ = 0;
  std::vector<std::string_view> tokens_;
};

struct RawElement {
  std::int64_t tag;
  int line;
  std::int64_t nodes[4];
};

struct RawMesh {
  std::vector<std::int64_t> node_tag;
  std::vector<Vec3> node_pos;
  std::vector<int> node_line;  // line of each node's tag
  std::vector<RawElement> tets, triangles;
  bool have_nodes = false, have_elements = false;
};

Result<void> read_format(Reader& r) {
  if (auto e = r.next_nonempty("expected $MeshFormat"); !e) return e;
  if (r.line() != "$MeshFormat") {
    return r.error("not a Gmsh .msh file (the first line is not $MeshFormat)");
  }
  if (auto e = r.next_nonempty("in $MeshFormat"); !e) return e;
  if (r.tokens().size() < 3) return r.error("$MeshFormat line must be 'version file-type data-size'");
  if (r.tokens()[0] != "4.1") {
    // the version is named only when it looks like one (messages never echo other file contents)
    const std::string_view v = r.tokens()[0];
    const bool numeric = v.size() <= 8 && v.find_first_not_of("0123456789.") == std::string_view::npos;
    return r.error("unsupported .msh version" + (numeric ? " " + std::string(v) : std::string()) +
                   " (only 4.1 is read; re-export with 'gmsh ... -format msh41')");
  }
  if (r.tokens()[1] != "0") {
    return r.error("binary .msh files are not supported (file-type is not 0); write ASCII with "
                   "'gmsh ... -format msh41' and without -bin");
  }
  if (auto e = r.next_nonempty("expected $EndMeshFormat"); !e) return e;
  if (r.line() != "$EndMeshFormat") return r.error("expected $EndMeshFormat");
  return {};
}

/// Reads the next line and checks it is the end marker of `section`.
Result<void> read_end(Reader& r, const std::string& section) {
  const std::string end = "$End" + section.substr(1);
  if (auto e = r.next_nonempty("expected " + end); !e) return e;
  if (r.line() != end) {
    return r.error("expected " + end + " (more entries than the section header announced?)");
  }
  return {};
}

Result<void> read_nodes(Reader& r, RawMesh& m, double scale) {
  if (m.have_nodes) return r.error("second $Nodes section");
  m.have_nodes = true;
  if (auto e = r.next_nonempty("in $Nodes header"); !e) return e;
  if (auto e = r.expect_tokens(4, "numEntityBlocks numNodes minNodeTag maxNodeTag"); !e) return e;
  auto nblocks = r.integer(0, "numEntityBlocks");
  if (!nblocks) return nblocks.error();
  auto nnodes = r.integer(1, "numNodes");
  if (!nnodes) return nnodes.error();
  if (*nblocks < 0 || *nnodes < 0) return r.error("negative count in $Nodes header");
  // every node takes two lines: a count beyond the file's lines (or the memory estimate) is refused
  // before anything is allocated
  if (auto e = mesh_detail::check_memory_estimate(r.path(), *nnodes); !e) return r.error(e.error().what);
  if (*nblocks > *nnodes) return r.error("$Nodes header announces more entity blocks than nodes");
  std::int64_t read = 0;
  for (std::int64_t b = 0; b < *nblocks; ++b) {
    if (auto e = r.next_nonempty("in $Nodes: expected an entity block header"); !e) return e;
    if (r.tokens()[0].starts_with("$")) {
      return r.error("$Nodes ends after " + std::to_string(b) + " of " + std::to_string(*nblocks) +
                     " entity blocks");
    }
    if (auto e = r.expect_tokens(4, "entityDim entityTag parametric numNodesInBlock"); !e) return e;
    auto dim = r.integer(0, "entityDim");
    if (!dim) return dim.error();
    auto parametric = r.integer(2, "parametric");
    if (!parametric) return parametric.error();
    auto count = r.integer(3, "numNodesInBlock");
    if (!count) return count.error();
    if (*count < 0 || *count > *nnodes - read) {  // by subtraction: no overflow
      return r.error("node block of " + std::to_string(*count) + " nodes exceeds the " +
                     std::to_string(*nnodes) + " announced in the $Nodes header");
    }
    // Parametric nodes carry one (curves) or two (surfaces) extra coordinates.
    const std::size_t ncoord = 3 + (*parametric ? static_cast<std::size_t>(std::clamp<std::int64_t>(*dim, 0, 2)) : 0);
    const std::size_t first = m.node_tag.size();
    for (std::int64_t i = 0; i < *count; ++i) {
      if (auto e = r.next_nonempty("in $Nodes: expected a node tag"); !e) return e;
      if (auto e = r.expect_tokens(1, "node tag"); !e) return e;
      auto tag = r.integer(0, "node tag");
      if (!tag) return tag.error();
      if (*tag <= 0) return r.error("node tag " + std::to_string(*tag) + " is not positive");
      m.node_tag.push_back(*tag);
      m.node_line.push_back(r.line_no());
    }
    for (std::int64_t i = 0; i < *count; ++i) {
      if (auto e = r.next_nonempty("in $Nodes: expected node coordinates"); !e) return e;
      if (auto e = r.expect_tokens(ncoord, "node coordinates x y z"); !e) return e;
      Vec3 p;
      for (int c = 0; c < 3; ++c) {
        auto v = r.real(static_cast<std::size_t>(c), "a node coordinate");
        if (!v) return v.error();
        if (!std::isfinite(*v)) {
          return r.error("node tag " + std::to_string(m.node_tag[first + static_cast<std::size_t>(i)]) +
                         " has a NaN or infinite coordinate");
        }
        p[c] = *v * scale;
      }
      for (int c = 0; c < 3; ++c) {
        if (!(std::abs(p[c]) <= kMaxCoordinate)) {
          return r.error("node tag " + std::to_string(m.node_tag[first + static_cast<std::size_t>(i)]) +
                         " has a coordinate of " + std::to_string(p[c]) + " m after scaling, beyond the " +
                         "+-1e6 m a mesh may span (wrong unit or scale?)");
        }
      }
      m.node_pos.push_back(p);
    }
    read += *count;
  }
  if (read != *nnodes) {
    return r.error("$Nodes header announces " + std::to_string(*nnodes) + " nodes but its blocks hold " +
                   std::to_string(read));
  }
  return read_end(r, "$Nodes");
}

Result<void> read_elements(Reader& r, RawMesh& m) {
  if (m.have_elements) return r.error("second $Elements section");
  m.have_elements = true;
  if (auto e = r.next_nonempty("in $Elements header"); !e) return e;
  if (auto e = r.expect_tokens(4, "numEntityBlocks numElements minElementTag maxElementTag"); !e) return e;
  auto nblocks = r.integer(0, "numEntityBlocks");
  if (!nblocks) return nblocks.error();
  auto nelem = r.integer(1, "numElements");
  if (!nelem) return nelem.error();
  if (*nblocks < 0 || *nelem < 0) return r.error("negative count in $Elements header");
  if (*nblocks > *nelem) return r.error("$Elements header announces more entity blocks than elements");
  std::int64_t read = 0;
  for (std::int64_t b = 0; b < *nblocks; ++b) {
    if (auto e = r.next_nonempty("in $Elements: expected an entity block header"); !e) return e;
    if (r.tokens()[0].starts_with("$")) {
      return r.error("$Elements ends after " + std::to_string(b) + " of " + std::to_string(*nblocks) +
                     " entity blocks");
    }
    if (auto e = r.expect_tokens(4, "entityDim entityTag elementType numElementsInBlock"); !e) return e;
    auto type = r.integer(2, "elementType");
    if (!type) return type.error();
    auto count = r.integer(3, "numElementsInBlock");
    if (!count) return count.error();
    if (*count < 0 || *count > *nelem - read) {  // by subtraction: no overflow
      return r.error("element block of " + std::to_string(*count) + " elements exceeds the " +
                     std::to_string(*nelem) + " announced in the $Elements header");
    }
    const bool keep = *type == kTriangle || *type == kTet;
    const std::size_t nnode = *type == kTet ? 4 : 3;
    for (std::int64_t i = 0; i < *count; ++i) {
      if (auto e = r.next_nonempty("in $Elements: expected an element"); !e) return e;
      if (r.tokens()[0].starts_with("$")) {
        return r.error("element block ends early: " + std::to_string(i) + " of " +
                       std::to_string(*count) + " elements");
      }
      if (!keep) continue;  // other element types: skipped
      if (auto e = r.expect_tokens(nnode + 1, *type == kTet ? "tetrahedron: tag and 4 node tags"
                                                             : "triangle: tag and 3 node tags");
          !e) {
        return e;
      }
      RawElement el{};
      auto tag = r.integer(0, "element tag");
      if (!tag) return tag.error();
      el.tag = *tag;
      el.line = r.line_no();
      for (std::size_t k = 0; k < nnode; ++k) {
        auto n = r.integer(k + 1, "node tag");
        if (!n) return n.error();
        el.nodes[k] = *n;
      }
      (*type == kTet ? m.tets : m.triangles).push_back(el);
    }
    read += *count;
  }
  if (read != *nelem) {
    return r.error("$Elements header announces " + std::to_string(*nelem) +
                   " elements but its blocks hold " + std::to_string(read));
  }
  return read_end(r, "$Elements");
}

Result<void> skip_section(Reader& r) {
  const std::string name = r.line();
  const std::string end = "$End" + name.substr(1);
  const int start = r.line_no();
  while (r.next()) {
    if (r.line() == end) return {};
  }
  return make_error(r.path() + ":" + std::to_string(start), "section " + name + " is not closed by " + end);
}

}  // namespace

namespace {
Result<VolumeMesh> read_gmsh(std::istream& in, const std::string& path, double scale);
}  // namespace

Result<VolumeMesh> load_gmsh(const std::string& path, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    return make_error(path, "scale must be a finite positive factor, got " + std::to_string(scale));
  }
  // a regular file within the mesh size cap (a device or pipe would be read without end)
  if (auto c = check_input_file(path, kMaxMeshBytes, "mesh file"); !c.ok()) return c.error();
  std::ifstream in(path);
  if (!in) return make_error(path, "cannot open file (unreadable)");
  return read_gmsh(in, path, scale);
}

Result<VolumeMesh> parse_gmsh(const std::string& text, const std::string& name, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    return make_error(name, "scale must be a finite positive factor, got " + std::to_string(scale));
  }
  std::istringstream in(text);
  return read_gmsh(in, name, scale);
}

namespace {
Result<VolumeMesh> read_gmsh(std::istream& in, const std::string& path, double scale) {
  Reader r(path, in);
  RawMesh raw;
  if (auto e = read_format(r); !e) return e.error();
  while (r.next()) {
    if (r.tokens().empty()) continue;
    if (r.line() == "$Nodes") {
      if (auto e = read_nodes(r, raw, scale); !e) return e.error();
    } else if (r.line() == "$Elements") {
      if (auto e = read_elements(r, raw); !e) return e.error();
    } else if (r.line().starts_with("$") && !r.line().starts_with("$End")) {
      if (auto e = skip_section(r); !e) return e.error();
    } else {
      return r.error("unexpected line outside any section");
    }
  }
  if (!raw.have_nodes) return make_error(path, "no $Nodes section");
  if (!raw.have_elements) return make_error(path, "no $Elements section");
  if (raw.tets.empty() && raw.triangles.empty()) {
    return make_error(path, "no triangles (type 2) or tetrahedra (type 4) in $Elements");
  }

  std::unordered_map<std::int64_t, std::int32_t> index_of_tag;
  index_of_tag.reserve(raw.node_tag.size());
  for (std::size_t i = 0; i < raw.node_tag.size(); ++i) {
    if (!index_of_tag.emplace(raw.node_tag[i], static_cast<std::int32_t>(i)).second) {
      return make_error(path + ":" + std::to_string(raw.node_line[i]),
                        "duplicate node tag " + std::to_string(raw.node_tag[i]));
    }
  }
  // Only nodes that a kept element uses, in file order.
  std::vector<std::int32_t> new_index(raw.node_tag.size(), -1);
  auto resolve = [&](const RawElement& el, std::size_t n, std::int32_t* out) -> Result<void> {
    for (std::size_t k = 0; k < n; ++k) {
      auto it = index_of_tag.find(el.nodes[k]);
      if (it == index_of_tag.end()) {
        return make_error(path + ":" + std::to_string(el.line),
                          "element " + std::to_string(el.tag) + " refers to node tag " +
                              std::to_string(el.nodes[k]) + ", which is not in $Nodes (dangling node tag)");
      }
      out[k] = it->second;
      new_index[static_cast<std::size_t>(it->second)] = 0;
    }
    return {};
  };
  std::vector<Tetrahedron> tets(raw.tets.size());
  std::vector<Triangle> tris(raw.triangles.size());
  for (std::size_t t = 0; t < raw.tets.size(); ++t) {
    if (auto e = resolve(raw.tets[t], 4, tets[t].v); !e) return e.error();
  }
  for (std::size_t t = 0; t < raw.triangles.size(); ++t) {
    if (auto e = resolve(raw.triangles[t], 3, tris[t].v); !e) return e.error();
  }
  VolumeMesh mesh;
  for (std::size_t i = 0; i < new_index.size(); ++i) {
    if (new_index[i] < 0) continue;
    new_index[i] = static_cast<std::int32_t>(mesh.nodes.size());
    mesh.nodes.push_back(raw.node_pos[i]);
    mesh.node_tags.push_back(raw.node_tag[i]);
  }
  for (auto& t : tets) {
    for (auto& v : t.v) v = new_index[static_cast<std::size_t>(v)];
  }
  for (auto& t : tris) {
    for (auto& v : t.v) v = new_index[static_cast<std::size_t>(v)];
  }

  // Element geometry, reported with the element's line.
  for (std::size_t t = 0; t < tets.size(); ++t) {
    const auto& v = tets[t].v;
    const Vec3 p[4] = {mesh.nodes[static_cast<std::size_t>(v[0])], mesh.nodes[static_cast<std::size_t>(v[1])],
                       mesh.nodes[static_cast<std::size_t>(v[2])], mesh.nodes[static_cast<std::size_t>(v[3])]};
    double lmax = 0.0;
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) lmax = std::max(lmax, norm(p[a] - p[b]));
    }
    const double vol = tet_signed_volume(p[0], p[1], p[2], p[3]);
    const double rel = lmax > 0.0 ? vol * 6.0 * std::sqrt(2.0) / (lmax * lmax * lmax) : 0.0;
    const std::string where = path + ":" + std::to_string(raw.tets[t].line);
    const std::string name = "tetrahedron element " + std::to_string(raw.tets[t].tag);
    if (!(std::abs(rel) > 1e-9)) return make_error(where, name + " has zero volume");
    if (rel < 0.0) {
      return make_error(where, name + " is inverted (negative volume " + std::to_string(vol) + " m^3)");
    }
  }
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto& v = tris[t].v;
    const Vec3& p0 = mesh.nodes[static_cast<std::size_t>(v[0])];
    const Vec3& p1 = mesh.nodes[static_cast<std::size_t>(v[1])];
    const Vec3& p2 = mesh.nodes[static_cast<std::size_t>(v[2])];
    const double lmax2 = std::max({norm2(p1 - p0), norm2(p2 - p1), norm2(p0 - p2)});
    if (!(norm(cross(p1 - p0, p2 - p0)) > 1e-10 * lmax2)) {
      return make_error(path + ":" + std::to_string(raw.triangles[t].line),
                        "triangle element " + std::to_string(raw.triangles[t].tag) +
                            " is degenerate (zero area)");
    }
  }
  mesh.tetrahedra = std::move(tets);
  mesh.triangles = std::move(tris);
  return mesh;
}
}  // namespace

Result<TissueModel> load_gmsh_model(const std::string& path, double scale,
                                    const TriangleMeshOptions& plate_options) {
  auto mesh = load_gmsh(path, scale);
  if (!mesh) return mesh.error();
  if (!mesh->tetrahedra.empty()) {
    // The file's triangles are boundary faces here; build_tet_mesh extracts its own boundary.
    // Keep only the nodes the tets use, in file order (a stray surface in the file must not
    // leave loose nodes); usually that is every node and the numbering is the VolumeMesh's.
    std::vector<std::int32_t> index(mesh->nodes.size(), -1);
    for (const Tetrahedron& t : mesh->tetrahedra) {
      for (std::int32_t v : t.v) index[static_cast<std::size_t>(v)] = 0;
    }
    std::vector<Vec3> nodes;
    for (std::size_t i = 0; i < index.size(); ++i) {
      if (index[i] < 0) continue;
      index[i] = static_cast<std::int32_t>(nodes.size());
      nodes.push_back(mesh->nodes[i]);
    }
    for (Tetrahedron& t : mesh->tetrahedra) {
      for (std::int32_t& v : t.v) v = index[static_cast<std::size_t>(v)];
    }
    return build_tet_mesh(nodes, mesh->tetrahedra, path);
  }
  return build_triangle_mesh(mesh->nodes, mesh->triangles, path, plate_options);
}

}  // namespace trocar
