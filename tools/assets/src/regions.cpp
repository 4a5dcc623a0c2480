// Regions derived from the anatomy (regions.h). Points are voxel centres (m, scene frame); every
// rule below is written for either side through `lateral`, +1 on the right, -1 on the left.
#include "regions.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

namespace trocar::assets::detail {

namespace {

constexpr double kLandmarkRadius = 0.008;  // m: touch tolerance around a landmark point

class Points {
 public:
  Points(const std::vector<LabelVolume>& volumes, const LabelTable& table)
      : volumes_(volumes), table_(table) {}

  // every voxel centre of `name`; an error if the table or the volumes lack it
  Result<const std::vector<Vec3>*> of(const std::string& name, const std::string& region) {
    auto it = cache_.find(name);
    if (it != cache_.end()) return &it->second;
    const Label* l = table_.find(name);
    if (l == nullptr) {
      return make_error("region '" + region + "'",
                        "needs label '" + name + "', which the label table does not define");
    }
    std::vector<Vec3> pts;
    for (const LabelVolume& v : volumes_) {
      for (int k = 0; k < v.nz; ++k) {
        for (int j = 0; j < v.ny; ++j) {
          for (int i = 0; i < v.nx; ++i) {
            if (v.labels[v.index(i, j, k)] == l->id) pts.push_back(v.point(i, j, k));
          }
        }
      }
    }
    if (pts.empty()) {
      return make_error("region '" + region + "'",
                        "needs label '" + name + "', which has no voxels");
    }
    return &cache_.emplace(name, std::move(pts)).first->second;
  }

 private:
  const std::vector<LabelVolume>& volumes_;
  const LabelTable& table_;
  std::map<std::string, std::vector<Vec3>> cache_;
};

Vec3 centroid(const std::vector<Vec3>& p) {
  Vec3 c;
  for (const Vec3& q : p) c += q;
  return c / static_cast<double>(p.size());
}

// the point minimising f
Vec3 argmin(const std::vector<Vec3>& p, const std::function<double(const Vec3&)>& f) {
  double best = std::numeric_limits<double>::infinity();
  Vec3 arg = p[0];
  for (const Vec3& q : p) {
    const double v = f(q);
    if (v < best) {
      best = v;
      arg = q;
    }
  }
  return arg;
}

// centroid of the points at distance r0..r1 from c (a structure crossing a sphere shell)
Vec3 shell_centroid(const std::vector<Vec3>& p, const Vec3& c, double r0, double r1, bool* found) {
  Vec3 s;
  int n = 0;
  for (const Vec3& q : p) {
    const double d = norm(q - c);
    if (d >= r0 && d <= r1) {
      s += q;
      ++n;
    }
  }
  *found = n > 0;
  return n > 0 ? s / n : c;
}

Doc point_region(const std::string& name, const std::string& kind, const std::string& label,
                 const Vec3& c, double radius) {
  return Doc::object()
      .set("name", Doc::string(name))
      .set("kind", Doc::string(kind))
      .set("label", Doc::string(label))
      .set("centre", Doc::vec3(c))
      .set("radius", Doc::number(radius));
}

Doc polygon_region(const std::string& name, const std::string& kind,
                   const std::vector<Vec3>& poly) {
  Vec3 c;
  for (const Vec3& p : poly) c += p;
  c /= static_cast<double>(poly.size());
  double radius = 0.0;
  Vec3 area2;  // twice the vector area
  Doc pts = Doc::array();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    radius = std::max(radius, norm(poly[i] - c));
    area2 += cross(poly[i] - c, poly[(i + 1) % poly.size()] - c);
    pts.push(Doc::vec3(poly[i]));
  }
  return Doc::object()
      .set("name", Doc::string(name))
      .set("kind", Doc::string(kind))
      .set("centre", Doc::vec3(c))
      .set("radius", Doc::number(radius))
      .set("polygon", std::move(pts))
      .set("area", Doc::number(0.5 * norm(area2)));
}

}  // namespace

Result<Doc> derive_regions(const std::vector<LabelVolume>& volumes, const LabelTable& table) {
  Points pts(volumes, table);
  Doc regions = Doc::array();
#define TROCAR_POINTS(var, label, region)        \
  auto var##_res = pts.of(label, region);        \
  if (!var##_res.ok()) return var##_res.error(); \
  const std::vector<Vec3>& var = *var##_res.value()

  // which way is lateral: the side of the midline the labelled wall lies on
  TROCAR_POINTS(fascia, "transversalis_fascia", "side");
  const double lateral = centroid(fascia).x >= 0.0 ? 1.0 : -1.0;

  // landmarks on a structure: the structure's voxel nearest its centroid
  for (const char* name :
       {"coopers_ligament", "inferior_epigastric_vessels", "vas_deferens", "spermatic_vessels",
        "external_iliac_artery", "external_iliac_vein", "iliopubic_tract", "femoral_canal"}) {
    TROCAR_POINTS(p, name, name);
    const Vec3 c = centroid(p);
    regions.push(point_region(name, "landmark", name,
                              argmin(p, [&c](const Vec3& q) { return norm2(q - c); }),
                              kLandmarkRadius));
  }
  // the pubic tubercle: the medial attachment of the iliopubic tract
  TROCAR_POINTS(ipt, "iliopubic_tract", "pubic_tubercle");
  const Vec3 tubercle = argmin(ipt, [lateral](const Vec3& q) { return lateral * q.x; });
  regions.push(
      point_region("pubic_tubercle", "landmark", "iliopubic_tract", tubercle, kLandmarkRadius));
  // the internal ring: the centre of its fascial margin, radius to the margin's middle
  TROCAR_POINTS(ring, "internal_ring", "internal_ring");
  const Vec3 ring_c = centroid(ring);
  double ring_r = 0.0;
  for (const Vec3& q : ring) ring_r += std::hypot(q.x - ring_c.x, q.y - ring_c.y);
  ring_r /= static_cast<double>(ring.size());
  regions.push(point_region("internal_ring", "landmark", "internal_ring", ring_c, ring_r));

  // triangle of doom: apex at the ring, the vas medially and the spermatic vessels laterally,
  // 0.03 m from the apex; the external iliac vessels lie under it
  TROCAR_POINTS(vas, "vas_deferens", "triangle_of_doom");
  TROCAR_POINTS(sperm, "spermatic_vessels", "triangle_of_doom");
  bool f1 = false, f2 = false, f3 = false, f4 = false;
  const Vec3 vas30 = shell_centroid(vas, ring_c, 0.028, 0.032, &f1);
  const Vec3 sp30 = shell_centroid(sperm, ring_c, 0.028, 0.032, &f2);
  if (f1 && f2) regions.push(polygon_region("triangle_of_doom", "danger", {ring_c, vas30, sp30}));
  // triangle of pain: lateral to the spermatic vessels, below the iliopubic tract
  const Vec3 sp15 = shell_centroid(sperm, ring_c, 0.013, 0.017, &f3);
  const Vec3 sp45 = shell_centroid(sperm, ring_c, 0.043, 0.047, &f4);
  std::vector<Vec3> ipt_lateral;
  for (const Vec3& q : ipt) {
    const double d = norm(q - ring_c);
    if (d >= 0.043 && d <= 0.047 && lateral * (q.x - ring_c.x) > 0.0) ipt_lateral.push_back(q);
  }
  if (f3 && f4 && !ipt_lateral.empty()) {
    regions.push(polygon_region("triangle_of_pain", "danger", {sp15, centroid(ipt_lateral), sp45}));
  }

  // myopectineal orifice (Fruchaud): tubercle, along Cooper's ligament to the iliopsoas, up to
  // the transversus arch above the ring, across to the rectus edge
  TROCAR_POINTS(cooper, "coopers_ligament", "mpo");
  TROCAR_POINTS(psoas, "iliopsoas", "mpo");
  TROCAR_POINTS(transversus, "transversus_abdominis", "mpo");
  TROCAR_POINTS(rectus, "rectus_abdominis", "mpo");
  const Vec3 cooper_end = argmin(cooper, [lateral](const Vec3& q) { return -lateral * q.x; });
  const Vec3 ipt_mid = argmin(ipt, [&](const Vec3& q) {
    return std::abs(norm(q - ring_c) - 0.03) + (lateral * (q.x - ring_c.x) > 0 ? 0 : 1);
  });
  const Vec3 psoas_edge = argmin(psoas, [&ipt_mid](const Vec3& q) { return norm2(q - ipt_mid); });
  const Vec3 arch = argmin(transversus, [&ring_c](const Vec3& q) {
    return std::abs(q.x - ring_c.x) < 0.005 ? q.y : std::numeric_limits<double>::infinity();
  });
  const Vec3 rectus_edge = argmin(rectus, [&arch, lateral](const Vec3& q) {
    return std::abs(q.y - arch.y) < 0.002 ? -lateral * q.x
                                          : std::numeric_limits<double>::infinity();
  });
  regions.push(polygon_region("myopectineal_orifice", "mpo",
                              {tubercle, cooper_end, psoas_edge, arch, rectus_edge}));

  // defects: for each sac, its opening on the cavity side (the voxels within 1 mm of the sac's
  // largest z), the radius of that opening and the depth of the sac
  for (const Label& l : table.labels) {
    if (l.variant.empty()) continue;
    auto sac_r = pts.of(l.name, "defect_" + l.variant);
    if (!sac_r.ok()) continue;  // a variant whose sac is not in these volumes
    const std::vector<Vec3>& sac = *sac_r.value();
    double zmax = -1e30, zmin = 1e30;
    for (const Vec3& q : sac) {
      zmax = std::max(zmax, q.z);
      zmin = std::min(zmin, q.z);
    }
    std::vector<Vec3> neck;
    for (const Vec3& q : sac) {
      if (q.z >= zmax - 0.001) neck.push_back(q);
    }
    const Vec3 nc = centroid(neck);
    double rms = 0.0;
    for (const Vec3& q : neck) rms += norm2(q - nc);
    rms = std::sqrt(rms / static_cast<double>(neck.size()));
    Doc d = point_region("defect_" + l.variant, "defect", l.name, nc, std::sqrt(2.0) * rms);
    d.set("variant", Doc::string(l.variant));
    d.set("sac_centroid", Doc::vec3(centroid(sac)));
    d.set("depth", Doc::number(zmax - zmin));
    regions.push(std::move(d));
  }
#undef TROCAR_POINTS
  return regions;
}

}  // namespace trocar::assets::detail
