// 0.1 m cube from the origin, tetrahedra. SI units (m).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 0.1, 0.1, 0.1};
Mesh.CharacteristicLengthMin = 0.025;
Mesh.CharacteristicLengthMax = 0.025;
