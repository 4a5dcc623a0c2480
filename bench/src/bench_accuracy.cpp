// trocar bench accuracy [--quick] --out DIR: what accuracy costs in time.
//
// Sweeps models x resolutions x integrators over five cases and writes DIR/accuracy.csv,
// DIR/accuracy.json, DIR/accuracy.md and DIR/accuracy_<case>.png (error vs time per 1 ms step,
// log-log, one series per model, Pareto front, 1 ms budget line). docs/accuracy.md explains the
// columns and holds one full run.
//
// Models: msd-naive, msd-thesis, fem-linear, fem-corotational (4-node tets), fem-quadratic and
// fem-corotational-quadratic (10-node tets on the same corner mesh), bullet-softbody.
//
// Error: per case, relative to the reference (cantilever/torsion: analytic; tension: input E and
// nu, max of the two relative errors; indentation: relative L2 norm of the force-depth curve
// against fem-linear on a finer mesh; plate-corner: the Morley plate FEM of the validation case).
// The error of a model does not depend on its integrator (both converge to the same static
// equilibrium); the integrator changes the time per step. Time per step = median wall time of one
// 1 ms step (all substeps an explicit integrator needs for stability).
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "accuracy.h"
#include "trocar/bench/benchmark.h"
#include "trocar/bench/thesis1d2d.h"
#include "trocar/bench/validation.h"
#include "trocar/mesh_builders.h"
#include "trocar/mesh_io.h"
#include "trocar/parameterize.h"
#include "trocar/result.h"
#include "trocar/step.h"
#include "trocar/tissue_state.h"

// TROCAR_BENCH_PLOTS is 1 when this build has the viewer (bench/CMakeLists.txt); the core build
// (TROCAR_WITH_VTK=OFF) compiles the other branch, which writes the CSV without plots.
#if TROCAR_BENCH_PLOTS
#include "trocar/viewer/plot.h"
#endif

namespace trocar::bench {
namespace {

using accuracy::Problem;
using accuracy::RunOptions;
using accuracy::RunRecord;
using Clock = std::chrono::steady_clock;

const char* kUsage =
    "usage: trocar bench accuracy [--quick] --out DIR\n"
    "       trocar bench accuracy --plots-from FILE.csv --out DIR\n"
    "  --quick             small sweep (3 coarse levels per case, < 2 min), used by the tests\n"
    "  --out DIR           output folder (created): accuracy.csv, accuracy.json, accuracy.md,\n"
    "                      accuracy_<case>.png\n"
    "  --plots-from FILE   no sweep: redraw the PNG plots from an accuracy.csv of an earlier run";

std::string fmt(double v, const char* f = "%.6g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') { o += "\\n"; continue; }
    o += c;
  }
  return o;
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

std::string join(const std::vector<double>& v, const char* sep) {
  std::string o;
  for (std::size_t i = 0; i < v.size(); ++i) o += (i ? sep : "") + fmt(v[i]);
  return o;
}

void progress(const RunRecord& r) {
  std::printf("  %-12s %-17s %-17s L%d  nodes %6lld  error %-10s step %8.3f ms  static %9.1f ms%s%s\n",
              r.case_name.c_str(), r.model.c_str(), r.integrator.c_str(), r.level,
              static_cast<long long>(r.nodes), fmt(r.error, "%.3e").c_str(), r.step_ms, r.static_ms,
              r.note.empty() ? "" : "  ", r.note.c_str());
  std::fflush(stdout);
}

// ---- the §6.4.1 plate: MSD numbers from the validation case itself (one code path) ----
void plate_corner(const RunOptions& o, std::vector<RunRecord>* out) {
  const ValidationCase* vc = find_validation_case("plate-corner");
  if (!vc) {
    RunRecord r;
    r.case_name = "plate-corner";
    r.model = "msd-thesis";
    r.ok = false;
    r.error = NAN;
    r.note = "validation case plate-corner is not registered";
    out->push_back(r);
    return;
  }
  std::vector<ValidationRow> rows;
  const auto t0 = Clock::now();
  vc->run(rows);
  const double val_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  double reference = NAN;
  const ValidationRow* pre = nullptr;
  const ValidationRow* nopre = nullptr;
  for (const ValidationRow& r : rows) {
    if (r.scheme == "wang-ch6" && r.quantity.find("linearised MSD") != std::string::npos) pre = &r;
    if (r.scheme == "wang-ch6-no-preload") nopre = &r;
    if (r.scheme == "fem-morley") reference = r.reference;
  }
  // timing of the same MSD model (mesh, flexion springs, wang-ch6), implicit Euler at 1 ms
  double step_ms = NAN, bytes = 0;
  std::int64_t nodes = 0, springs = 0, tris = 0;
  auto mesh = load_gmsh(thesis1d2d::asset_path("assets/meshes/plate_32x24.msh"));
  if (mesh) {
    TriangleMeshOptions topt;
    topt.flexion_springs = true;
    auto model = build_triangle_mesh(mesh->nodes, mesh->triangles, "plate_32x24", topt);
    Material m;
    m.name = "plate-6.4.1";
    m.young_modulus = 1e11;
    m.poisson_ratio = 0.3;
    m.density = 900;
    m.thickness = 1e-3;
    if (model && parameterize(*model, m, Scheme::kWangCh6)) {
      for (std::size_t i = 0; i < model->node_rest_pos.size(); ++i)
        if (model->node_rest_pos[i].x < 1e-9) model->node_kind[i] = NodeKind::kPinned;
      nodes = model->node_count();
      springs = model->spring_count();
      tris = static_cast<std::int64_t>(model->surface_triangles.size());
      bytes = static_cast<double>(nodes) * (sizeof(Vec3) * 5 + 2 * sizeof(double) + 1) +
              static_cast<double>(springs) * (sizeof(SpringEnds) + 4 * sizeof(double) + 1);
      TissueState s = make_rest_state(*model);
      s.external_force.back() = Vec3(0, 0, -1.0);
      StepInputs in;
      in.gravity = Vec3{0, 0, 0};
      StepSettings st;
      st.integrator = Integrator::kImplicitEuler;
      st.dt = 1e-3;
      StepWorkspace ws;
      (void)step(*model, s, in, st, ws);
      std::vector<double> times;
      for (int k = 0; k < o.timing_steps; ++k) {
        const auto t1 = Clock::now();
        (void)step(*model, s, in, st, ws);
        times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t1).count());
      }
      std::sort(times.begin(), times.end());
      step_ms = times[times.size() / 2];
    }
  }
  auto add = [&](const ValidationRow* v, const char* model_name, const char* what) {
    RunRecord r;
    r.case_name = "plate-corner";
    r.model = model_name;
    r.integrator = "implicit-euler";
    r.level = 1;
    r.spacing = NAN;
    r.nodes = nodes;
    r.springs = springs;
    r.elements = tris;
    r.quantity = "max |w| m";
    r.reference_name = "Morley plate FEM (validation plate-corner)";
    r.norm = "max-relative";
    r.static_ms = val_ms;
    r.step_ms = step_ms;
    r.steps_per_second = step_ms > 0 ? 1000.0 / step_ms : 0;
    r.memory_bytes = bytes;
    if (!v) {
      r.ok = false;
      r.error = NAN;
      r.note = "validation row missing";
    } else {
      r.measured = {v->measured};
      r.reference = {v->reference};
      r.error = v->error;  // the validation case's own number
      r.note = std::string(what) + "; static time = whole validation case (incl. its reference)";
    }
    out->push_back(r);
  };
  add(pre, "msd-thesis",
      "wang-ch6 with preload, small-deflection answer, from trocar validate plate-corner");
  add(nopre, "msd-naive", "same springs with P = 0 (the validation's unpreloaded model)");
  for (RunRecord& r : accuracy::run_bullet_plate(reference, o)) out->push_back(r);
}

#if TROCAR_BENCH_PLOTS  // only the plots draw the front
// Pareto front (minimise time and error) of the runs with finite numbers, sorted by time.
std::vector<const RunRecord*> pareto(const std::vector<const RunRecord*>& runs) {
  std::vector<const RunRecord*> pts;
  for (const RunRecord* r : runs)
    if (std::isfinite(r->error) && r->error > 0 && std::isfinite(r->step_ms) && r->step_ms > 0) pts.push_back(r);
  std::sort(pts.begin(), pts.end(), [](const RunRecord* a, const RunRecord* b) { return a->step_ms < b->step_ms; });
  std::vector<const RunRecord*> front;
  double best = 1e300;
  for (const RunRecord* r : pts) {
    if (r->error < best) {
      front.push_back(r);
      best = r->error;
    }
  }
  return front;
}
#endif

bool write_outputs(const std::string& dir, const std::vector<RunRecord>& runs, double total_s, bool quick) {
  // CSV
  {
    std::ofstream f(dir + "/accuracy.csv");
    if (!f) return false;
    f << "case,model,integrator,level,spacing_m,nodes,springs,elements,measured,reference,error,norm,"
         "step_ms,static_ms,steps_per_second,substeps,memory_bytes,ok,quantity,reference_name,note\n";
    for (const RunRecord& r : runs) {
      f << r.case_name << ',' << r.model << ',' << r.integrator << ',' << r.level << ',' << fmt(r.spacing) << ','
        << r.nodes << ',' << r.springs << ',' << r.elements << ',' << csv_escape(join(r.measured, ";")) << ','
        << csv_escape(join(r.reference, ";")) << ',' << fmt(r.error) << ',' << r.norm << ',' << fmt(r.step_ms)
        << ',' << fmt(r.static_ms) << ',' << fmt(r.steps_per_second) << ',' << r.substeps << ','
        << fmt(r.memory_bytes, "%.0f") << ',' << (r.ok ? 1 : 0) << ',' << csv_escape(r.quantity) << ','
        << csv_escape(r.reference_name) << ',' << csv_escape(r.note) << '\n';
    }
  }
  // JSON
  {
    std::ofstream f(dir + "/accuracy.json");
    if (!f) return false;
    auto num = [](double v) { return std::isfinite(v) ? fmt(v, "%.9g") : std::string("null"); };
    auto arr = [&](const std::vector<double>& v) {
      std::string o = "[";
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i) o += ',';
        o += num(v[i]);
      }
      return o + "]";
    };
    f << "{\n  \"benchmark\": \"accuracy\",\n  \"quick\": " << (quick ? "true" : "false")
      << ",\n  \"total_seconds\": " << num(total_s) << ",\n  \"runs\": [\n";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const RunRecord& r = runs[i];
      f << "    {\"case\": \"" << r.case_name << "\", \"model\": \"" << r.model << "\", \"integrator\": \""
        << r.integrator << "\", \"level\": " << r.level << ", \"spacing_m\": " << num(r.spacing)
        << ", \"nodes\": " << r.nodes << ", \"springs\": " << r.springs << ", \"elements\": " << r.elements
        << ", \"measured\": " << arr(r.measured) << ", \"reference\": " << arr(r.reference)
        << ", \"error\": " << num(r.error) << ", \"norm\": \"" << r.norm << "\", \"step_ms\": " << num(r.step_ms)
        << ", \"static_ms\": " << num(r.static_ms) << ", \"steps_per_second\": " << num(r.steps_per_second)
        << ", \"substeps\": " << r.substeps << ", \"memory_bytes\": " << num(r.memory_bytes)
        << ", \"ok\": " << (r.ok ? "true" : "false") << ", \"quantity\": \"" << json_escape(r.quantity)
        << "\", \"reference_name\": \"" << json_escape(r.reference_name) << "\", \"note\": \""
        << json_escape(r.note) << "\"}" << (i + 1 < runs.size() ? "," : "") << "\n";
    }
    f << "  ]\n}\n";
  }
  // Markdown
  {
    std::ofstream f(dir + "/accuracy.md");
    if (!f) return false;
    f << "# Accuracy vs time (" << (quick ? "--quick" : "full") << " sweep, " << fmt(total_s, "%.0f") << " s)\n\n";
    std::vector<std::string> cases;
    for (const RunRecord& r : runs)
      if (std::find(cases.begin(), cases.end(), r.case_name) == cases.end()) cases.push_back(r.case_name);
    for (const std::string& c : cases) {
      const RunRecord* first = nullptr;
      for (const RunRecord& r : runs) if (r.case_name == c) { first = &r; break; }
      f << "## " << c << "\n\n" << "Quantity: " << first->quantity << "; reference: " << first->reference_name
        << "; error norm: " << first->norm << ".\n\n";
      f << "| model | integrator | level | nodes | springs | elements | error | step ms (1 ms of sim) | substeps | static ms | memory KiB |\n";
      f << "|---|---|---|---|---|---|---|---|---|---|---|\n";
      for (const RunRecord& r : runs) {
        if (r.case_name != c) continue;
        f << "| " << r.model << " | " << r.integrator << " | " << r.level << " | " << r.nodes << " | " << r.springs
          << " | " << r.elements << " | " << fmt(r.error, "%.3g") << " | " << fmt(r.step_ms, "%.3g") << " | "
          << r.substeps << " | " << fmt(r.static_ms, "%.3g") << " | " << fmt(r.memory_bytes / 1024.0, "%.0f") << " |\n";
      }
      // best within the 1 ms budget
      const RunRecord* best = nullptr;
      for (const RunRecord& r : runs)
        if (r.case_name == c && r.ok && std::isfinite(r.error) && r.step_ms > 0 && r.step_ms <= 1.0 &&
            (!best || r.error < best->error)) best = &r;
      if (best) {
        f << "\nMost accurate within a 1 ms step: **" << best->model << "** (" << best->integrator << ", level "
          << best->level << ", " << best->nodes << " nodes): error " << fmt(best->error, "%.3g") << " at "
          << fmt(best->step_ms, "%.3g") << " ms.\n";
      }
      f << "\n";
    }
  }
  return true;
}

// One CSV line into fields ("..." quoting with "" for a quote, as csv_escape writes).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        f.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        f.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      f.emplace_back();
    } else if (c != '\r') {
      f.back() += c;
    }
  }
  return f;
}

// The fields the plots need, from an accuracy.csv; an error names the file and line.
Result<std::vector<RunRecord>> read_runs_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return make_error(path, "cannot open");
  std::string line;
  if (!std::getline(in, line)) return make_error(path, "empty file");
  const std::vector<std::string> header = split_csv(line);
  auto column = [&](const char* name) -> int {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  };
  const int c_case = column("case"), c_model = column("model"), c_int = column("integrator"),
            c_level = column("level"), c_err = column("error"), c_step = column("step_ms"),
            c_ok = column("ok");
  if (c_case < 0 || c_model < 0 || c_int < 0 || c_level < 0 || c_err < 0 || c_step < 0 || c_ok < 0)
    return make_error(path, "not an accuracy.csv (needs case, model, integrator, level, error, "
                            "step_ms and ok columns)");
  std::vector<RunRecord> runs;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> f = split_csv(line);
    if (f.size() != header.size())
      return make_error(path + ":" + std::to_string(line_no),
                        std::to_string(f.size()) + " fields, the header has " +
                            std::to_string(header.size()));
    RunRecord r;
    r.case_name = f[static_cast<std::size_t>(c_case)];
    r.model = f[static_cast<std::size_t>(c_model)];
    r.integrator = f[static_cast<std::size_t>(c_int)];
    r.level = std::atoi(f[static_cast<std::size_t>(c_level)].c_str());
    r.error = std::strtod(f[static_cast<std::size_t>(c_err)].c_str(), nullptr);
    r.step_ms = std::strtod(f[static_cast<std::size_t>(c_step)].c_str(), nullptr);
    r.ok = f[static_cast<std::size_t>(c_ok)] == "1";
    runs.push_back(r);
  }
  if (runs.empty()) return make_error(path, "no runs");
  return runs;
}

#if TROCAR_BENCH_PLOTS
void write_plots(const std::string& dir, const std::vector<RunRecord>& runs, std::vector<std::string>* errors) {
  std::vector<std::string> cases;
  for (const RunRecord& r : runs)
    if (std::find(cases.begin(), cases.end(), r.case_name) == cases.end()) cases.push_back(r.case_name);
  for (const std::string& c : cases) {
    viewer::Plot plot;
    plot.title = "accuracy vs cost: " + c;
    plot.x_label = "wall time per 1 ms step (ms)";
    plot.y_label = "relative error";
    plot.log_x = plot.log_y = true;
    std::map<std::string, viewer::PlotSeries> by_model;
    std::vector<const RunRecord*> mine;
    for (const RunRecord& r : runs) {
      if (r.case_name != c) continue;
      mine.push_back(&r);
      const std::string key = r.model + " / " + r.integrator;
      auto& s = by_model[key];
      s.name = key;
      s.x.push_back(r.step_ms);
      s.y.push_back(r.error);
    }
    for (auto& [k, s] : by_model) plot.series.push_back(s);
    viewer::PlotSeries front;
    front.name = "Pareto front";
    front.line = true;
    front.width = 1.5;
    for (const RunRecord* r : pareto(mine)) {
      front.x.push_back(r->step_ms);
      front.y.push_back(r->error);
    }
    if (!front.x.empty()) plot.series.push_back(front);
    plot.vertical_lines.push_back({1.0, "1 ms haptic budget"});
    auto res = viewer::write_plot_png(plot, dir + "/accuracy_" + c + ".png");
    if (!res) errors->push_back(res.error().message());
  }
}
#endif

int run_accuracy(const std::vector<std::string>& args) {
  bool quick = false;
  std::string out, plots_from;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--quick") quick = true;
    else if (args[i] == "--out" && i + 1 < args.size()) out = args[++i];
    else if (args[i] == "--plots-from" && i + 1 < args.size()) plots_from = args[++i];
    else {
      std::fprintf(stderr, "trocar bench accuracy: unknown or incomplete option '%s'\n%s\n", args[i].c_str(), kUsage);
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, "trocar bench accuracy: --out DIR is required\n%s\n", kUsage);
    return 2;
  }
  ::mkdir(out.c_str(), 0755);
  struct stat sb{};
  if (::stat(out.c_str(), &sb) != 0 || !S_ISDIR(sb.st_mode)) {
    std::fprintf(stderr, "trocar bench accuracy: cannot create output folder '%s'\n", out.c_str());
    return 1;
  }
  if (!plots_from.empty()) {
    auto runs = read_runs_csv(plots_from);
    if (!runs) {
      std::fprintf(stderr, "trocar bench accuracy: %s\n", runs.error().message().c_str());
      return 1;
    }
#if TROCAR_BENCH_PLOTS
    std::vector<std::string> errors;
    write_plots(out, *runs, &errors);
    for (const std::string& e : errors) std::fprintf(stderr, "trocar bench accuracy: %s\n", e.c_str());
    if (!errors.empty()) return 1;
    std::printf("wrote the plots of %zu runs from %s into %s\n", runs->size(), plots_from.c_str(),
                out.c_str());
    return 0;
#else
    std::fprintf(stderr, "trocar bench accuracy: this build has no VTK plots\n");
    return 1;
#endif
  }
  RunOptions opt;
  opt.quick = quick;
  opt.timing_steps = quick ? 5 : 15;
  opt.bullet_max_steps = quick ? 800 : 8000;
  const auto t0 = Clock::now();
  std::vector<RunRecord> runs;
  auto keep = [&](const RunRecord& r) { progress(r); runs.push_back(r); };

  struct CaseDef {
    const char* name;
    Problem (*build)(int);
    std::vector<int> quick_levels, full_levels;
    bool bullet;
    // 10-node runs stop here: a T10 mesh has ~7x the nodes of its corner mesh, and at these
    // levels the analytic cases are already converged to 0.01-1 % (the rest is model error)
    int max_quadratic_level;
  };
  const CaseDef defs[] = {
      {"cantilever", &accuracy::cantilever_problem, {1, 2, 3}, {1, 2, 3, 4, 5, 6}, true, 4},
      {"tension", &accuracy::tension_problem, {1, 2, 3}, {1, 2, 3, 4, 5}, true, 3},
      {"torsion", &accuracy::torsion_problem, {1, 2, 3}, {1, 2, 3, 4, 5, 6}, false, 4},
      {"indentation", &accuracy::indentation_problem, {1, 2, 3}, {1, 2, 3, 4, 5, 6}, false, 3},
  };
  for (const CaseDef& d : defs) {
    std::printf("case %s\n", d.name);
    const std::vector<int>& levels = quick ? d.quick_levels : d.full_levels;
    std::vector<double> indentation_reference;
    if (std::string(d.name) == "indentation") {
      // The reference stays fem-linear: on this case T10 is no better one. The force-depth curve is
      // dominated by which top nodes the sticking rule captures, and that set changes with every
      // mesh, so neither element order converges monotonically (fem-linear L2/4/6/8 and
      // fem-quadratic L1..5 both scatter by ~15 % at 2 mm depth).
      const int ref_level = levels.back() + (quick ? 1 : 2);
      Problem ref = d.build(ref_level);
      ref.reference = {1, 1, 1, 1};  // placeholder, replaced by the result itself
      RunRecord rr = accuracy::run_fem(ref, FemFormulation::kLinear, RunOptions{quick, 1});
      indentation_reference = rr.measured;
      std::printf("  reference: fem-linear level %d (%lld nodes): F = %s N\n", ref_level,
                  static_cast<long long>(rr.nodes), join(rr.measured, ", ").c_str());
    }
    for (int level : levels) {
      Problem p = d.build(level);
      if (!indentation_reference.empty()) p.reference = indentation_reference;
      for (const RunRecord& r : accuracy::run_msd(p, false, opt)) keep(r);
      for (const RunRecord& r : accuracy::run_msd(p, true, opt)) keep(r);
      keep(accuracy::run_fem(p, FemFormulation::kLinear, opt));
      keep(accuracy::run_fem(p, FemFormulation::kCorotational, opt));
      if (level <= d.max_quadratic_level) {
        keep(accuracy::run_fem(p, FemFormulation::kLinear, opt, FemElementOrder::kQuadratic));
        keep(accuracy::run_fem(p, FemFormulation::kCorotational, opt, FemElementOrder::kQuadratic));
      }
      if (d.bullet) keep(accuracy::run_bullet(p, opt));
    }
  }
  std::printf("case plate-corner\n");
  {
    std::vector<RunRecord> plate;
    plate_corner(opt, &plate);
    for (const RunRecord& r : plate) keep(r);
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!write_outputs(out, runs, total_s, quick)) {
    std::fprintf(stderr, "trocar bench accuracy: cannot write into '%s'\n", out.c_str());
    return 1;
  }
  int status = 0;
#if TROCAR_BENCH_PLOTS
  std::vector<std::string> plot_errors;
  write_plots(out, runs, &plot_errors);
  for (const std::string& e : plot_errors) {
    std::fprintf(stderr, "trocar bench accuracy: plot: %s\n", e.c_str());
    status = 1;
  }
#else
  std::fprintf(stderr, "trocar bench accuracy: built without the viewer (TROCAR_WITH_VTK=OFF): no PNG plots\n");
#endif
  std::printf("wrote %s/accuracy.{csv,json,md}%s; %zu runs in %.1f s\n", out.c_str(),
              TROCAR_BENCH_PLOTS ? " and plots" : "", runs.size(), total_s);
  return status;
}

BenchmarkRegistration reg{{"accuracy", "accuracy vs time per step: MSD, FEM, Bullet soft body", kUsage, &run_accuracy}};

}  // namespace
}  // namespace trocar::bench
