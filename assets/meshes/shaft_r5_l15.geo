// Wang (2005) Ch. 7 circular shaft: radius 0.05 m, length 0.15 m along +z from z = 0. SI units (m).
SetFactory("OpenCASCADE");
Cylinder(1) = {0, 0, 0, 0, 0, 0.15, 0.05};
Mesh.CharacteristicLengthMin = 0.013;
Mesh.CharacteristicLengthMax = 0.013;
