// Organ-like closed surface for collision/render tests: an ellipsoid with semi-axes 0.06 m (x),
// 0.04 m (y), 0.025 m (z) centred at the origin. Written as an ASCII STL surface. SI units (m).
SetFactory("OpenCASCADE");
Sphere(1) = {0, 0, 0, 1};
Dilate {{0, 0, 0}, {0.06, 0.04, 0.025}} { Volume{1}; }
Mesh.CharacteristicLengthMin = 0.012;
Mesh.CharacteristicLengthMax = 0.012;
