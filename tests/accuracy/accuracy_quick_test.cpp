// `trocar bench accuracy --quick`: runs, writes all its files, every CSV row has a finite error and
// time, and the MSD plate-corner error is the one `trocar validate plate-corner` reports.
#include <catch2/catch.hpp>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "trocar/bench/benchmark.h"
#include "trocar/bench/validation.h"

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') { cur += '"'; ++i; }
      else if (c == '"') quoted = false;
      else cur += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::size_t file_size(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  return f ? static_cast<std::size_t>(f.tellg()) : 0;
}

}  // namespace

TEST_CASE("accuracy: the quick sweep writes complete, finite results", "[accuracy]") {
  const trocar::bench::Benchmark* b = nullptr;
  for (const auto& x : trocar::bench::benchmarks())
    if (std::string(x.name) == "accuracy") b = &x;
  REQUIRE(b != nullptr);
  const std::string dir = std::string(TROCAR_BINARY_DIR) + "/accuracy-quick-test";
  CHECK(b->run({"--bogus"}) == 2);
  CHECK(b->run({"--quick"}) == 2);  // --out is required
  REQUIRE(b->run({"--quick", "--out", dir}) == 0);

  for (const char* f : {"accuracy.csv", "accuracy.json", "accuracy.md"}) {
    INFO(f);
    CHECK(file_size(dir + "/" + f) > 100);
  }
  for (const char* c : {"cantilever", "tension", "torsion", "indentation", "plate-corner"}) {
    const std::string png = dir + "/accuracy_" + c + ".png";
    INFO(png);
    REQUIRE(file_size(png) > 1000);
    std::ifstream f(png, std::ios::binary);
    char sig[8] = {};
    f.read(sig, 8);
    CHECK(std::string(sig + 1, 3) == "PNG");
  }

  std::ifstream csv(dir + "/accuracy.csv");
  std::string line;
  REQUIRE(std::getline(csv, line));
  const auto header = split_csv(line);
  auto col = [&](const char* name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    FAIL("missing column " << name);
    return std::size_t{0};
  };
  const std::size_t c_case = col("case"), c_model = col("model"), c_err = col("error"),
                    c_step = col("step_ms"), c_levels = col("level");
  int rows = 0;
  double plate_msd_error = NAN;
  std::vector<std::string> models;
  std::map<std::string, std::set<std::string>> levels_per_case;
  std::map<std::string, double> error_of;  // "case/model/level"
  while (std::getline(csv, line)) {
    const auto f = split_csv(line);
    REQUIRE(f.size() == header.size());
    ++rows;
    INFO(line);
    const double err = std::stod(f[c_err]);
    const double step = std::stod(f[c_step]);
    CHECK(std::isfinite(err));
    CHECK(std::isfinite(step));
    CHECK(step >= 0.0);
    if (std::find(models.begin(), models.end(), f[c_model]) == models.end()) models.push_back(f[c_model]);
    levels_per_case[f[c_case] + "/" + f[c_model]].insert(f[c_levels]);
    error_of[f[c_case] + "/" + f[c_model] + "/" + f[c_levels]] = err;
    if (f[c_case] == "plate-corner" && f[c_model] == "msd-thesis") plate_msd_error = err;
  }
  CHECK(rows > 30);
  for (const char* m : {"msd-naive", "msd-thesis", "fem-linear", "fem-corotational",
                        "fem-quadratic", "fem-corotational-quadratic", "bullet-softbody"}) {
    INFO(m);
    CHECK(std::find(models.begin(), models.end(), m) != models.end());
  }
  for (const char* key : {"cantilever/fem-linear", "tension/msd-thesis", "torsion/fem-corotational",
                          "indentation/msd-naive", "cantilever/bullet-softbody"}) {
    INFO(key);
    CHECK(levels_per_case[key].size() >= 3);  // the full sweep has >= 4
  }

  // 10-node tets reach the analytic answers within 1 % at quick level 3 (cantilever: 0.87 %, the
  // Poisson restraint of the clamp at nu = 0.3; torsion: 0.008 %), where the 4-node tets are
  // 32 % and 19 % off
  for (const char* key :
       {"cantilever/fem-quadratic/3", "torsion/fem-quadratic/3", "tension/fem-quadratic/3"}) {
    INFO(key);
    REQUIRE(error_of.count(key) == 1);
    CHECK(error_of[key] < 0.01);
  }
  CHECK(error_of["torsion/fem-quadratic/3"] < 0.1 * error_of["torsion/fem-linear/3"]);

  // one code path: the error the study reports for the §6.4.1 corner load is the validation's
  const trocar::bench::ValidationCase* vc = trocar::bench::find_validation_case("plate-corner");
  REQUIRE(vc != nullptr);
  std::vector<trocar::bench::ValidationRow> vrows;
  vc->run(vrows);
  double val_error = NAN;
  for (const auto& r : vrows)
    if (r.scheme == "wang-ch6" && r.quantity.find("linearised MSD") != std::string::npos)
      val_error = r.error;
  REQUIRE(std::isfinite(val_error));
  CHECK(plate_msd_error == Approx(val_error).epsilon(1e-5));  // CSV keeps 6 significant digits

  // the plots can be redrawn from the CSV alone, and a broken CSV is an error naming its line
  const std::string redraw = std::string(TROCAR_BINARY_DIR) + "/accuracy-quick-test-redraw";
  std::remove((redraw + "/accuracy_torsion.png").c_str());
  REQUIRE(b->run({"--plots-from", dir + "/accuracy.csv", "--out", redraw}) == 0);
  CHECK(file_size(redraw + "/accuracy_torsion.png") > 1000);
  {
    std::ofstream bad(redraw + "/broken.csv");
    bad << "case,model,integrator,level,error,step_ms,ok\ncantilever,msd-naive,implicit-euler,1,0.5\n";
  }
  CHECK(b->run({"--plots-from", redraw + "/broken.csv", "--out", redraw}) == 1);
  CHECK(b->run({"--plots-from", redraw + "/no-such.csv", "--out", redraw}) == 1);
}
