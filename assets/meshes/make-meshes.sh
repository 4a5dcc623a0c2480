#!/usr/bin/env bash
# Regenerates the example meshes from their .geo sources with Debian's gmsh (4.8.4 made the
# committed files). Run from anywhere: bash assets/meshes/make-meshes.sh
# Output: Gmsh .msh 4.1 ASCII, SI units (m). Nothing is downloaded.
set -euo pipefail
cd "$(dirname "$0")"
command -v gmsh >/dev/null || { echo "make-meshes.sh: gmsh not found (apt-get install gmsh)" >&2; exit 1; }
# -nt 1: single-threaded meshing, so the output is the same run to run.
gmsh -2 plate_32x24.geo      -format msh41 -nt 1 -o plate_32x24.msh
gmsh -2 plate_32x24_hole.geo -format msh41 -nt 1 -o plate_32x24_hole.msh
gmsh -3 shaft_r5_l15.geo     -format msh41 -nt 1 -o shaft_r5_l15.msh
gmsh -3 cube_10.geo          -format msh41 -nt 1 -o cube_10.msh
gmsh -3 cube_10_fine.geo     -format msh41 -nt 1 -o cube_10_fine.msh
gmsh -3 tissue_block.geo     -format msh41 -nt 1 -o tissue_block.msh
# Surface mesh (2D mesh of the ellipsoid's boundary) as ASCII STL.
gmsh -2 organ_ellipsoid.geo  -format stl -nt 1 -o organ_ellipsoid.stl
