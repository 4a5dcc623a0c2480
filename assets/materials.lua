-- Material library for Trocar scenarios. A tissue names one of these with
--   tissue "x" { material = "peritoneum", ... }
-- or starts from one and overrides fields:
--   material = { base = "peritoneum", E = 0.2e6 }
--
-- Keys (SI units): E (Pa, Young's modulus), nu (Poisson's ratio, -1 < nu < 0.5), density (kg/m^3),
-- thickness (m, membranes and plates; 0 for solids), damping (1/s, node damping per unit mass),
-- tear_strain (engineering strain counted as damage; 0 = never), description.
-- Orders of magnitude from the team's domain notes (soft tissue E about 1-100 kPa, fascia in the
-- MPa range); the two drill materials match the flap reference scene (engine scenes_flap.h).

material "peritoneum" {
  E = 0.1e6, nu = 0.25, density = 1000, thickness = 0.0005, damping = 40, tear_strain = 0.4,
  description = "peritoneal membrane modelled as a thin sheet; tear at 40 % strain",
}

material "abdominal-wall" {
  E = 10e3, nu = 0.25, density = 1000, thickness = 0, damping = 30, tear_strain = 0.5,
  description = "soft abdominal wall block under the peritoneum (a soft-tissue E of 10 kPa)",
}

material "liver" {
  E = 5e3, nu = 0.3, density = 1060, thickness = 0, damping = 20, tear_strain = 0.3,
  description = "liver parenchyma; E in the 3-10 kPa range used by SOFA and iMSTK demos",
}

material "stomach" {
  E = 108e3, nu = 0.4, density = 1050, thickness = 0.003, damping = 30, tear_strain = 0.35,
  description = "stomach wall as in iMSTK's hernia note (108 kPa, nu = 0.4)",
}

material "fascia" {
  E = 5e6, nu = 0.3, density = 1100, thickness = 0.001, damping = 50, tear_strain = 0.15,
  description = "transversalis fascia / ligament, MPa range",
}

material "hernia-mesh" {
  E = 20e6, nu = 0.3, density = 900, thickness = 0.0005, damping = 10, tear_strain = 0.5,
  description = "polypropylene hernia mesh treated as isotropic (the real mesh is anisotropic)",
}

material "vessel" {
  E = 1e6, nu = 0.45, density = 1060, thickness = 0.001, damping = 40, tear_strain = 0.3,
  description = "vessel wall and vas deferens, order of 1 MPa (textbook order, verify per vessel)",
}

material "bone" {
  E = 10e9, nu = 0.3, density = 1900, thickness = 0, damping = 50, tear_strain = 0,
  description = "pubic bone; scenes pin it (rigid), so only its mass and contact matter",
}
