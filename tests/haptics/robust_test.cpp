// Issue 14 at the device layer: the documented keyframe CSV works as documented (jaws open until
// jaw_close is 1), CSV messages never quote the file, and device paths say what is wrong with them.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "trocar/haptics/device_factory.h"
#include "trocar/haptics/scripted_device.h"

using namespace trocar;
using namespace trocar::haptics;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// the CSV example of docs/haptics.md, section "Scripted keyframes"
std::string doc_example() {
  std::ifstream in(TROCAR_SOURCE_DIR "/docs/haptics.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const auto at = doc.find("```\n# grasp, lift, release");
  REQUIRE(at != std::string::npos);
  const auto end = doc.find("```", at + 4);
  return doc.substr(at + 4, end - at - 4);
}

}  // namespace

TEST_CASE("robust 7: the documented jaw_close CSV without a jaw column opens and closes the jaws",
          "[robust][haptics]") {
  auto keys = parse_keyframes_csv(doc_example(), "doc.csv");
  REQUIRE(keys.ok());
  ScriptedDevice dev(std::move(keys.value()), "doc");
  DeviceInput in;
  dev.read(0.0, &in);
  CHECK(in.jaw_angle > 0.3);  // open at t = 0: a grasp is possible
  CHECK((in.buttons & kButtonJawClose) == 0);
  dev.read(1.0, &in);
  CHECK((in.buttons & kButtonJawClose) != 0);
  CHECK(in.jaw_angle < 0.05);  // closed while jaw_close is 1
  dev.read(2.5, &in);
  CHECK(in.jaw_angle > 0.3);  // open again at the end
  // with a jaw column the angle is taken as given
  auto given = parse_keyframes_csv("t,x,y,z,jaw\n0,0,0,0,0\n1,0,0,0,0.2\n", "jaw.csv");
  REQUIRE(given.ok());
  CHECK(given->front().jaw_angle == 0.0);
}

TEST_CASE("robust 3/5: keyframe CSV messages never quote the file, hostile lines stay bounded",
          "[robust][haptics]") {
  auto secret = parse_keyframes_csv("root:x:0:0:root:/root:/bin/bash\n", "/etc/passwd");
  REQUIRE_FALSE(secret.ok());
  CHECK_FALSE(contains(secret.error().message(), "root"));
  auto cell = parse_keyframes_csv("t,x,y,z\n0,0,hunter2,0\n", "f.csv");
  REQUIRE_FALSE(cell.ok());
  CHECK_FALSE(contains(cell.error().message(), "hunter2"));
  auto commas = parse_keyframes_csv("t,x,y,z\n" + std::string(1u << 20, ',') + "\n", "c.csv");
  REQUIRE_FALSE(commas.ok());
  CHECK(contains(commas.error().message(), "expected 4 values"));
  CHECK_FALSE(load_keyframes_csv("/dev/zero").ok());  // a device is not read without end
  CHECK(contains(load_keyframes_csv("/dev/zero").error().message(), "not a regular file"));
}

TEST_CASE("robust 9: a device path says what is wrong with it", "[robust][haptics]") {
  const auto missing = make_device("plugin:/no/such/libdev.so");
  REQUIRE_FALSE(missing.ok());
  CHECK(contains(missing.error().message(), "not found"));
  const std::string dir = std::filesystem::temp_directory_path().string();
  const auto folder = load_plugin_device(dir, "");
  REQUIRE_FALSE(folder.ok());
  CHECK(contains(folder.error().message(), "folder"));
  CHECK_FALSE(contains(folder.error().message(), "not found"));
  const auto dev = load_plugin_device("/dev/null", "");
  REQUIRE_FALSE(dev.ok());
  CHECK(contains(dev.error().message(), "not a regular file"));
}
