// The FEM tests use the reference set-ups the convergence benchmark uses (bench/, fem_cases.h).
#pragma once

#include "trocar/bench/fem_cases.h"

namespace fem_test = trocar::bench::fem_cases;
