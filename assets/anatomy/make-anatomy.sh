#!/usr/bin/env bash
# Regenerates the inguinal anatomy assets (docs/anatomy.md): the label table, the right phantom
# and its mirror, then the pipeline on each side. Deterministic; run from anywhere with a built
# trocar (TROCAR=path/to/trocar, default build/apps/trocar). Needs Debian's gmsh for the tet
# volumes. The commands print one line per structure with its time (docs/performance.md).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
trocar="${TROCAR:-$root/build/apps/trocar}"
cd "$root/assets/anatomy"
for side in right left; do
  rm -rf "inguinal_$side"
  "$trocar" asset phantom --side "$side" --voxel 0.0005 --out "inguinal_$side" --labels labels.csv
  "$trocar" asset build "inguinal_$side" --triangles 1000
done
