// 0.1 m cube from the origin, tetrahedra, twice as fine as cube_10.geo. SI units (m).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 0.1, 0.1, 0.1};
Mesh.CharacteristicLengthMin = 0.0125;
Mesh.CharacteristicLengthMax = 0.0125;
