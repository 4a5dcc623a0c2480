// The inguinal phantom (phantom.h). Every dimension below is in metres with its source; the
// sources are listed in full in docs/anatomy.md. "derived" marks a value computed from sourced
// ones, "textbook" one that no source in the reference sheet gives (to be verified).
#include "trocar/assets/phantom.h"

#include <cmath>

#include "phantom_shapes.h"

namespace trocar::assets {

using phantom::Box3;
using phantom::Shape;

namespace {

// --- the region: midline to beyond the ASIS, below the pubis to above the ring, wall to psoas
constexpr double kXMax = 0.150;  // ASIS at x ~ 0.123 (below) plus margin
constexpr double kYMin = -0.035, kYMax = 0.100;
constexpr double kZMin = -0.020, kZMax = 0.060;

// --- frame landmarks
// Pubic tubercle ~0.025 m lateral of the midline on the pubic crest (textbook).
constexpr double kTubercleX = 0.025;
// PT-to-ASIS 0.11-0.13 m (cadaver study; Uzel 2011): 0.12 m. The inguinal ligament / iliopubic
// tract rises ~35 degrees from the horizontal (textbook): tan(35 deg) = 0.700.
constexpr double kIptSlope = 0.700;
// Deep ring 41 % of PT->ASIS along the ligament (Conaghan 2004): 0.049 m from PT (derived), i.e.
// at x = 0.025 + 0.049 cos 35 = 0.065; it sits just above the tract, which forms its lower edge.
const Vec3 kRingCentre{0.065, 0.037, -0.0005};
// Ring opening ~0.01-0.015 m, oval with a vertical long axis (textbook; Gray's for the shape).
constexpr double kRingHoleA = 0.0050, kRingHoleB = 0.0065;

// the lower edge of the wall: the iliopubic tract line, from the tubercle up to the ASIS
double wall_edge_y(double x) {
  return std::max(0.0, kIptSlope * (x - kTubercleX));
}
// the lateral edge of rectus abdominis: ~0.03 m from the midline at the pubis, widening
// upwards so that the inferior epigastric vessels cross it ~0.06 m above the symphysis
// (anatomyexpert: a third of the way to the umbilicus) (derived)
double rectus_edge_x(double y) {
  return 0.030 + 0.25 * std::max(0.0, y);
}
// the arch of transversus abdominis above the ring and Hesselbach's triangle: 0.025 m above the
// tract medially (the floor of the triangle is fascia only, Netter 253), closing to 0.006 m near
// the ASIS where the muscle arises from the tract (Gilroy 1992) (derived)
double transversus_floor_y(double x) {
  const double rise = x <= 0.09 ? 0.025 : (x >= 0.13 ? 0.006 : 0.025 - (x - 0.09) * (0.019 / 0.04));
  return wall_edge_y(x) + rise;
}
bool in_ring_hole(const Vec3& p) {
  return phantom::in_ellipse(p, kRingCentre, kRingHoleA, kRingHoleB);
}

struct Painted {
  std::uint8_t id;
  Shape shape;
};

// Later entries paint over earlier ones where they touch (a vessel lying on bone keeps its wall).
std::vector<Painted> normal_anatomy() {
  std::vector<Painted> s;
  // 14 iliopsoas: psoas along the pelvic brim (radius 0.018 m, textbook) and iliacus in the fossa
  s.push_back({14, phantom::tube({{0.090, 0.105, 0.056}, {0.100, -0.040, 0.004}}, 0.018)});
  s.push_back({14, phantom::slab({{0.105, 0.050, 0.024}, {kXMax, kYMax, 0.040}},
                                 [](const Vec3&) { return true; })});
  // 4 pubic bone: body beside the symphysis and the superior ramus (radius 0.0075 m, textbook)
  s.push_back({4, phantom::slab({{0.002, kYMin, 0.0}, {0.026, -0.001, 0.016}},
                                [](const Vec3&) { return true; })});
  s.push_back({4, phantom::tube({{0.015, -0.008, 0.008}, {0.095, -0.006, 0.016}}, 0.0075)});
  // 5 pubic symphysis: the fibrocartilage disc, half of its ~4 mm width on this side (textbook)
  s.push_back({5, phantom::slab({{0.0, kYMin, 0.001}, {0.002, -0.001, 0.015}},
                                [](const Vec3&) { return true; })});
  // 6 Cooper's ligament on the pecten pubis: 0.06 m long (Pulatoglu 2020: 0.059-0.065 m),
  //   4 mm wide (working value 3-5 mm), from the tubercle laterally
  s.push_back({6, phantom::tube({{0.024, 0.0005, 0.012}, {0.084, 0.0015, 0.0175}}, 0.002)});
  // 1 transversalis fascia: the inner face of the wall, 1 mm thick (sheet limit of a 0.5 mm
  //   grid; real 0.1-0.5 mm, textbook), above the tract, with the deep ring's opening
  s.push_back({1, phantom::slab({{0.0, 0.0, -0.001}, {kXMax, kYMax, 0.0}}, [](const Vec3& p) {
                 return p.y >= wall_edge_y(p.x) && !in_ring_hole(p);
               })});
  // 2 transversus abdominis: 5.5 mm (Rho 2013, men), lateral of rectus, above its arch
  s.push_back({2, phantom::slab({{0.0, 0.0, -0.0065}, {kXMax, kYMax, -0.001}}, [](const Vec3& p) {
                 return p.x >= rectus_edge_x(p.y) && p.y >= transversus_floor_y(p.x);
               })});
  // 3 rectus abdominis: 8.1 mm (Sudan CT 2021), from the linea alba (4 mm half width, textbook)
  //   to its lateral edge; inserts on the pubic crest (y = 0)
  s.push_back({3, phantom::slab({{0.004, 0.0, -0.0091}, {kXMax, kYMax, -0.001}},
                                [](const Vec3& p) { return p.x <= rectus_edge_x(p.y); })});
  // 7 iliopubic tract: the band along the wall's lower edge, tubercle to ASIS (4 mm, a gap in
  //   the literature; Gilroy 1992, Teoh 1999 for its course)
  s.push_back({7, phantom::tube({{kTubercleX, 0.0015, 0.001}, {0.125, 0.0715, 0.001}}, 0.002)});
  // 15 internal ring: the fascial margin of the opening (3 mm band)
  s.push_back(
      {15, phantom::elliptic_ring(kRingCentre, kRingHoleA + 0.0015, kRingHoleB + 0.0015, 0.0015)});
  // 9 external iliac artery, 7.5 mm (CTA mean; use 6-9 mm), along the psoas' medial border to
  //   the mid-inguinal point under the tract; ASIS-to-vessels 0.06 m (cadaver study) (derived)
  s.push_back({9, phantom::tube({{0.060, 0.100, 0.042},
                                 {0.070, 0.045, 0.016},
                                 {0.073, 0.015, 0.005},
                                 {0.075, -0.035, -0.014}},
                                0.00375)});
  // 10 external iliac vein, 12 mm (IVUS 12.8-13.5 mm; use 10-14), medial to the artery
  s.push_back({10, phantom::tube({{0.046, 0.100, 0.046},
                                  {0.052, 0.045, 0.020},
                                  {0.056, 0.012, 0.006},
                                  {0.058, -0.035, -0.014}},
                                 0.006)});
  // 8 inferior epigastric vessels: artery 1.9-3.7 mm with venae comitantes (Petrossian 1994,
  //   Mustafa 2021) as one 4 mm bundle; from the distal external iliac just above the ligament,
  //   hugging the ring's medial border, 0.05 m from the midline at the mid-inguinal point
  //   (CTA 2015: 0.0517 +- 0.0093 m), to the rectus edge ~0.06 m up (derived)
  s.push_back({8, phantom::tube({{0.0705, 0.031, 0.0115},
                                 {0.0600, 0.030, 0.0045},
                                 {0.0560, 0.040, 0.0025},
                                 {0.0500, 0.060, 0.0025},
                                 {0.0400, 0.100, 0.0020}},
                                0.002)});
  // 11 vas deferens, 2.5 mm (use 2-3 mm): out of the ring, round the epigastric vessels' origin,
  //   over the external iliac vein, medially down into the pelvis (Semmelweis notes)
  s.push_back({11, phantom::tube({{0.064, 0.034, -0.010},
                                  {0.063, 0.033, 0.001},
                                  {0.062, 0.029, 0.009},
                                  {0.061, 0.028, 0.020},
                                  {0.054, 0.026, 0.025},
                                  {0.040, 0.018, 0.031},
                                  {0.020, 0.004, 0.037}},
                                 0.00125)});
  // 12 spermatic (testicular) vessels, a 2.4 mm bundle (artery 0.2-1.9 mm, Urology 2004; vein
  //   diameters a gap): out of the ring laterally and up along the psoas
  s.push_back({12, phantom::tube({{0.066, 0.036, -0.010},
                                  {0.067, 0.037, 0.001},
                                  {0.074, 0.039, 0.006},
                                  {0.082, 0.042, 0.011},
                                  {0.092, 0.060, 0.019},
                                  {0.100, 0.100, 0.033}},
                                 0.0012)});
  // 13 femoral canal: ring ~0.0125 m across and canal ~0.0125 m long (Gray's / Moore), between
  //   Cooper's ligament (behind), the tract (in front), the lacunar ligament (medial) and the
  //   femoral vein (lateral)
  s.push_back({13, phantom::tapered({0.042, 0.007, 0.005}, {0.043, -0.012, -0.006}, 0.005, 0.005)});
  return s;
}

// The sacs: peritoneum pushed through each defect, a closed solid filling the protrusion.
// EHS size 2 (0.015-0.03 m, Miserez 2007); depth a gap (working 0.02-0.04 m for small indirect).
std::vector<Painted> defect_sacs() {
  std::vector<Painted> s;
  // 20 indirect: through the deep ring, lateral to the epigastric vessels, forwards and medially
  //    along the inguinal canal (0.03 m deep)
  s.push_back(
      {20, phantom::tapered({0.065, 0.037, 0.0005}, {0.058, 0.030, -0.028}, 0.0055, 0.009)});
  // 21 direct: in Hesselbach's triangle (medial to the vessels, above the tract, lateral to
  //    rectus), 0.02 m deep
  s.push_back(
      {21, phantom::tapered({0.048, 0.026, -0.0015}, {0.048, 0.022, -0.020}, 0.008, 0.0105)});
  // 22 femoral: down the femoral canal, below the tract, medial to the femoral vein
  s.push_back(
      {22, phantom::tapered({0.042, 0.006, 0.004}, {0.043, -0.015, -0.010}, 0.0045, 0.007)});
  return s;
}

Result<LabelVolume> paint(const PhantomOptions& o, const std::vector<Painted>& shapes) {
  if (!(o.voxel >= 0.0002 && o.voxel <= 0.001)) {
    return make_error("phantom",
                      "voxel size must be 0.0002..0.001 m, got " + std::to_string(o.voxel));
  }
  LabelVolume v;
  v.spacing = {o.voxel, o.voxel, o.voxel};
  // voxel centres at half a voxel inside the region, so x = 0 is a voxel face: the mirrored left
  // side meets the right one at the midline without a shared column
  v.nx = static_cast<int>(std::lround(kXMax / o.voxel));
  v.ny = static_cast<int>(std::lround((kYMax - kYMin) / o.voxel));
  v.nz = static_cast<int>(std::lround((kZMax - kZMin) / o.voxel));
  v.origin = {0.5 * o.voxel, kYMin + 0.5 * o.voxel, kZMin + 0.5 * o.voxel};
  if (auto r = check_volume_shape("phantom", v.nx, v.ny, v.nz, v.spacing); !r) return r.error();
  v.labels.assign(static_cast<std::size_t>(v.nx) * static_cast<std::size_t>(v.ny) *
                      static_cast<std::size_t>(v.nz),
                  0);
  auto first = [&](double lo, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((lo - origin) / o.voxel)), 0, n - 1);
  };
  auto last = [&](double hi, double origin, int n) {
    return std::clamp(static_cast<int>(std::ceil((hi - origin) / o.voxel)), 0, n - 1);
  };
  for (const Painted& p : shapes) {
    const Box3& b = p.shape.box;
    for (int k = first(b.lo.z, v.origin.z, v.nz); k <= last(b.hi.z, v.origin.z, v.nz); ++k) {
      for (int j = first(b.lo.y, v.origin.y, v.ny); j <= last(b.hi.y, v.origin.y, v.ny); ++j) {
        for (int i = first(b.lo.x, v.origin.x, v.nx); i <= last(b.hi.x, v.origin.x, v.nx); ++i) {
          if (p.shape.inside(v.point(i, j, k))) v.labels[v.index(i, j, k)] = p.id;
        }
      }
    }
  }
  if (o.side == Side::kLeft) return mirror_x(v);
  return v;
}

}  // namespace

const char* phantom_label_csv() {
  return "id,name,kind,color,texture,variant\n"
         "1,transversalis_fascia,deformable,#d9d2c3,fascia,\n"
         "2,transversus_abdominis,deformable,#b04a3c,muscle,\n"
         "3,rectus_abdominis,deformable,#a8433a,muscle,\n"
         "4,pubic_bone,rigid,#e8dcc0,bone,\n"
         "5,pubic_symphysis,rigid,#d0d8cc,bone,\n"
         "6,coopers_ligament,rigid,#f0ecdc,fascia,\n"
         "7,iliopubic_tract,rigid,#e4ddd0,fascia,\n"
         "8,inferior_epigastric_vessels,deformable,#b0303a,artery,\n"
         "9,external_iliac_artery,deformable,#c82828,artery,\n"
         "10,external_iliac_vein,deformable,#4a5aa8,vein,\n"
         "11,vas_deferens,deformable,#f2efe6,cord,\n"
         "12,spermatic_vessels,deformable,#8a5a9a,vein,\n"
         "13,femoral_canal,deformable,#e8d080,fat,\n"
         "14,iliopsoas,deformable,#a04838,muscle,\n"
         "15,internal_ring,deformable,#e0d8c8,fascia,\n"
         "20,sac_indirect,deformable,#e8b8b0,peritoneum,indirect\n"
         "21,sac_direct,deformable,#e8b8b0,peritoneum,direct\n"
         "22,sac_femoral,deformable,#e8b8b0,peritoneum,femoral\n";
}

Result<LabelVolume> make_phantom(const PhantomOptions& options) {
  return paint(options, normal_anatomy());
}

Result<LabelVolume> make_phantom_defects(const PhantomOptions& options) {
  return paint(options, defect_sacs());
}

}  // namespace trocar::assets
