// Content errors in models and materials come back as messages naming the object and the problem.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "test_models.h"
#include "trocar/material.h"

using namespace trocar;

namespace {
std::string message_of(const Result<void>& r) { return r.ok() ? std::string() : r.error().message(); }
}  // namespace

TEST_CASE("validate_model accepts a complete model") {
  CHECK(validate_model(test::oscillator(0.01, 10.0)).ok());
}

TEST_CASE("validate_model: zero rest length") {
  TissueModel m = test::oscillator(0.01, 10.0);
  m.spring_rest_length[0] = 0.0;
  const std::string msg = message_of(validate_model(m));
  CHECK_THAT(msg, Catch::Contains("oscillator") && Catch::Contains("zero or invalid rest length"));
}

TEST_CASE("validate_model: non-positive mass on a free node") {
  TissueModel m = test::oscillator(0.01, 10.0);
  m.node_mass[1] = 0.0;
  CHECK_THAT(message_of(validate_model(m)), Catch::Contains("node 1 has non-positive mass"));
}

TEST_CASE("validate_model: NaN coordinates") {
  TissueModel m = test::oscillator(0.01, 10.0);
  m.node_rest_pos[1].y = std::numeric_limits<double>::quiet_NaN();
  CHECK_THAT(message_of(validate_model(m)), Catch::Contains("non-finite rest position"));
}

TEST_CASE("validate_model: a spring to a missing node and a spring to itself") {
  TissueModel m = test::oscillator(0.01, 10.0);
  m.spring_nodes[0].b = 7;
  CHECK_THAT(message_of(validate_model(m)), Catch::Contains("refers to a node outside"));
  m.spring_nodes[0].b = 0;
  CHECK_THAT(message_of(validate_model(m)), Catch::Contains("to itself"));
}

TEST_CASE("validate_model: negative stiffness") {
  TissueModel m = test::oscillator(0.01, 10.0);
  m.spring_stiffness[0] = -1.0;
  CHECK_THAT(message_of(validate_model(m)), Catch::Contains("negative or non-finite stiffness"));
}

TEST_CASE("validate_material rejects impossible materials") {
  Material good{"wall", 2.0e4, 0.45, 1050.0, 0.0, 1.0, 0.3};
  CHECK(validate_material(good).ok());
  Material m = good;
  m.poisson_ratio = 0.5;
  CHECK_THAT(message_of(validate_material(m)), Catch::Contains("material 'wall'") &&
                                                   Catch::Contains("poisson_ratio"));
  m = good;
  m.young_modulus = 0.0;
  CHECK_THAT(message_of(validate_material(m)), Catch::Contains("young_modulus 0 Pa is out of range (0, 1e+12] Pa"));
  m = good;
  m.density = -3.0;
  CHECK_THAT(message_of(validate_material(m)), Catch::Contains("density"));
  m = good;
  m.young_modulus = std::nan("");
  CHECK_FALSE(validate_material(m).ok());
}
