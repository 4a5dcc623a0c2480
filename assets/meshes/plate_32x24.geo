// Wang (2005) Ch. 6 plate: 0.32 m x 0.24 m, corner at the origin, z = 0. SI units (m).
// Target element size 0.014 m gives a few hundred nodes.
h = 0.014;
Point(1) = {0.00, 0.00, 0, h};
Point(2) = {0.32, 0.00, 0, h};
Point(3) = {0.32, 0.24, 0, h};
Point(4) = {0.00, 0.24, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Mesh.Algorithm = 6;  // Frontal-Delaunay: well-shaped triangles
