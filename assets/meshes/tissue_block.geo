// Abdominal-wall tissue block: 0.12 m (x) x 0.10 m (y) x 0.03 m (z, thickness) from the origin,
// tetrahedra. SI units (m).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 0.12, 0.10, 0.03};
Mesh.CharacteristicLengthMin = 0.008;
Mesh.CharacteristicLengthMax = 0.008;
