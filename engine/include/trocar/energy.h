// Energies of a tissue, J. Used by tests (energy drift, passivity) and by the stability guard.
#pragma once

#include "trocar/step.h"

namespace trocar {

struct EnergyReport {
  double kinetic = 0.0;   // sum 1/2 m v^2 over free nodes
  double elastic = 0.0;   // sum over springs of P (l - L) + 1/2 k (l - L)^2, plus attachments
  double gravity = 0.0;   // -sum m g . x over free nodes
  double total() const { return kinetic + elastic + gravity; }
};

EnergyReport compute_energy(const TissueModel& model, const TissueState& state,
                            const StepInputs& inputs);

}  // namespace trocar
