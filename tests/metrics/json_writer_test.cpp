// The header-only JSON object writer (trocar/json_writer.h) that scripting and session write their
// event payloads with: escaping and numbers read back through the metrics parser.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "trocar/json_writer.h"
#include "trocar/metrics/json.h"

using namespace trocar;

TEST_CASE("json writer: strings are escaped and read back unchanged", "[json]") {
  const std::string nasty = std::string("quote \" backslash \\ newline \n tab \t cr \r bell \x07 nul ") +
                            '\0' + " unit \x1f end, UTF-8 \xc3\xa9";
  std::string out;
  json::ObjectWriter w(out);
  w.string("text", nasty).string("ke\"y", "v");
  w.close();
  CHECK(out.find('\n') == std::string::npos);
  CHECK(out.find("\\u0007") != std::string::npos);
  CHECK(out.find("\\u0000") != std::string::npos);
  auto v = metrics::json::parse(out);
  REQUIRE(v.ok());
  CHECK((*v)["text"].as_string() == nasty);
  CHECK((*v)["ke\"y"].as_string() == "v");
}

TEST_CASE("json writer: numbers, fixed decimals, integers, booleans, non-finite as null", "[json]") {
  std::string out;
  json::ObjectWriter w(out);
  w.number("third", 1.0 / 3.0)
      .number("int", 42.0)
      .fixed("f6", 0.4155178, 6)
      .integer("n", -7)
      .boolean("yes", true)
      .number("inf", std::numeric_limits<double>::infinity())
      .fixed("nan", std::nan(""), 6);
  w.close();
  CHECK(out == R"({"third":0.3333333333333333,"int":42,"f6":0.415518,"n":-7,"yes":true,"inf":null,"nan":null})");
  auto v = metrics::json::parse(out);
  REQUIRE(v.ok());
  CHECK((*v)["third"].as_number() == 1.0 / 3.0);
  CHECK((*v)["inf"].is_null());
  // the metrics writer uses the same text
  CHECK(metrics::json::number_text(1.0 / 3.0) == "0.3333333333333333");
  std::string empty;
  json::ObjectWriter e(empty);
  CHECK(e.close() == "{}");
}
