#pragma once
// Controller parameters from the scenario, computed the same way in every process (the HPPC
// needs each plant's closed-loop model, hence its PI gains, without asking the plant).

#include "core/plant_control/hpp_controller.h"
#include "core/plant_control/plant_controller.h"
#include "core/scenario/scenario.h"

namespace hpp {

// The plant's nominal model G_n = C_A1·G_A (reduced for the WT) from nominal device parameters (the real ones may
// differ: parameter-uncertainty studies change only the devices) and its C_A1 lag.
TransferFunction PlantNominalModel(const Scenario& scenario, PlantId plant);
// Plant controller parameters: strategy (forced to kNone in centralized mode: the assets then
// run no FC and the plant only tracks P* + offset), gains (explicit or tuned), FROB.
PlantControllerParams PlantControllerParamsFor(const Scenario& scenario, PlantId plant);
HppControllerParams HppControllerParamsFor(const Scenario& scenario);

}  // namespace hpp
