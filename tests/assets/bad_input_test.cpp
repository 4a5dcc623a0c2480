// Bad input to the asset tools: every error names the file and the offending value.
#include <catch2/catch.hpp>

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>

#include "assets_test_util.h"
#include "trocar/assets/asset_build.h"
#include "trocar/assets/label_table.h"
#include "trocar/assets/label_volume.h"

using namespace trocar;
using namespace trocar::assets;
using namespace trocar::test;

namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("bad input: a volume with a label the table does not know", "[assets][bad]") {
  ScratchDir dir;
  LabelVolume v = small_volume();
  v.labels[v.index(2, 3, 4)] = 99;
  v.labels[v.index(5, 3, 4)] = 99;
  REQUIRE(write_label_volume(v, dir.file("volume.vti")).ok());
  write_file(dir.file("labels.csv"), small_labels_csv());
  BuildOptions o;
  o.dir = dir.path();
  o.regions = false;
  auto r = build_assets(o);
  REQUIRE_FALSE(r.ok());
  const std::string m = r.error().message();
  CHECK(contains(m, dir.file("volume.vti") + ": label value 99 is not in the label table"));
  CHECK(contains(m, "2 voxels, first at voxel (2, 3, 4)"));
}

TEST_CASE("bad input: a missing structure, a missing table, a missing volume", "[assets][bad]") {
  ScratchDir dir;
  REQUIRE(write_label_volume(small_volume(), dir.file("volume.vti")).ok());
  write_file(dir.file("labels.csv"), small_labels_csv());
  BuildOptions o;
  o.dir = dir.path();
  o.regions = false;
  o.only = {"ball", "spleen"};
  auto r1 = build_assets(o);
  REQUIRE_FALSE(r1.ok());
  CHECK(contains(r1.error().message(), "unknown structure 'spleen' (not in the label table)"));
  // regions need the phantom's structures: the synthetic volume has none
  o.only = {"ball"};
  o.regions = true;
  o.tetrahedralize = false;
  auto r2 = build_assets(o);
  REQUIRE_FALSE(r2.ok());
  CHECK(contains(r2.error().message(),
                 "needs label 'transversalis_fascia', which the label table does not define"));
  o.labels = dir.file("nope.csv");
  auto r3 = build_assets(o);
  REQUIRE_FALSE(r3.ok());
  CHECK(r3.error().message() ==
        dir.file("nope.csv") + ": cannot open the label table (missing or not a regular file)");
  auto r4 = read_label_volume(dir.file("absent.vti"));
  REQUIRE_FALSE(r4.ok());
  CHECK(r4.error().message() ==
        dir.file("absent.vti") + ": cannot open the label volume (missing or not a regular file)");
}

TEST_CASE("bad input: label tables", "[assets][bad]") {
  const std::string h = "id,name,kind,color,texture,variant\n";
  auto err = [](const std::string& text) {
    auto r = parse_label_table(text, "t.csv");
    return r.ok() ? std::string("(accepted)") : r.error().message();
  };
  CHECK(err("id,name\n") == "t.csv:1: the header must be 'id,name,kind,color,texture,variant'");
  CHECK(err(h + "0,x,rigid,#000000,bone,\n") ==
        "t.csv:2: label id must be an integer 1..255 (0 is background), got '0'");
  CHECK(err(h + "256,x,rigid,#000000,bone,\n").find("got '256'") != std::string::npos);
  CHECK(err(h + "1,x,rigid,#000000,bone,\n1,y,rigid,#000000,bone,\n") ==
        "t.csv:3: label id 1 is listed twice");
  CHECK(err(h + "1,X-y,rigid,#000000,bone,\n").find("got 'X-y'") != std::string::npos);
  CHECK(err(h + "1,x,soft,#000000,bone,\n") ==
        "t.csv:2: kind must be 'rigid' or 'deformable', got 'soft'");
  CHECK(err(h + "1,x,rigid,red,bone,\n") == "t.csv:2: color must be #rrggbb, got 'red'");
  CHECK(err(h + "1,x,rigid,#000000,chrome,\n").find("unknown texture 'chrome'") !=
        std::string::npos);
  CHECK(err(h + "1,x,rigid,#000000,bone,inguinal\n").find("unknown variant 'inguinal'") !=
        std::string::npos);
  CHECK(err(h + "1,x,rigid,#000000,bone\n") ==
        "t.csv:2: expected 6 fields (id,name,kind,color,texture,variant), got 5");
}

TEST_CASE("bad input: volumes that are not uint8 labels, or in millimetres", "[assets][bad]") {
  ScratchDir dir;
  write_file(dir.file("text.vti"), "hello\n");
  auto r1 = read_label_volume(dir.file("text.vti"));
  REQUIRE_FALSE(r1.ok());
  CHECK(r1.error().message() == dir.file("text.vti") + ": not a VTK XML image data (.vti) file");

  auto write_image = [&](const std::string& name, double spacing, bool floats) {
    vtkNew<vtkImageData> image;
    image->SetDimensions(4, 4, 4);
    image->SetSpacing(spacing, spacing, spacing);
    if (floats) {
      vtkNew<vtkFloatArray> a;
      a->SetName("labels");
      a->SetNumberOfTuples(64);
      a->FillValue(1.0f);
      image->GetPointData()->SetScalars(a);
    } else {
      image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
    }
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetFileName(dir.file(name).c_str());
    w->SetInputData(image);
    REQUIRE(w->Write() == 1);
  };
  write_image("float.vti", 0.001, true);
  auto r2 = read_label_volume(dir.file("float.vti"));
  REQUIRE_FALSE(r2.ok());
  CHECK(contains(r2.error().message(),
                 dir.file("float.vti") +
                     ": the label array must be one-component unsigned char (uint8), got float"));
  write_image("mm.vti", 0.5, false);
  auto r3 = read_label_volume(dir.file("mm.vti"));
  REQUIRE_FALSE(r3.ok());
  CHECK(contains(r3.error().message(),
                 dir.file("mm.vti") + ": voxel spacing 0.500000 is over 0.01 m"));
  CHECK(contains(r3.error().message(), "guessed unit: mm"));
}

TEST_CASE("label volume: write and read back bit-exact", "[assets][vti]") {
  ScratchDir dir;
  const LabelVolume v = small_volume();
  REQUIRE(write_label_volume(v, dir.file("v.vti")).ok());
  auto back = read_label_volume(dir.file("v.vti"));
  REQUIRE(back.ok());
  CHECK(back->nx == v.nx);
  CHECK(back->ny == v.ny);
  CHECK(back->nz == v.nz);
  CHECK(back->spacing.y == v.spacing.y);
  CHECK(back->labels == v.labels);
  // zlib compression keeps the mostly empty volume small
  CHECK(std::filesystem::file_size(dir.file("v.vti")) < v.labels.size() / 10);
}
