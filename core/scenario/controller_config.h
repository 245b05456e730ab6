#pragma once
// Controller parameters from the scenario, computed the same way in every process (the HPPC
// needs each plant's closed-loop model, hence its PI gains, without asking the plant). DDS-free
// and bus-free, beside the scenario it reads.
//
// The architecture (hpp.architecture) is resolved here and nowhere else: FcInAssets() is the
// only reader of the field, and every node's params builder takes what the node does from it
// and from the functions below; no node looks at the architecture itself.
//   distributed  FFR and FCR in every asset on its local frequency (paper Fig. 8); the plants
//                compensate them with their strategy (FROB, ...) and pass the reserves down.
//   centralized  FFR and FCR in the HPPC on the HPP PoC frequency, sent to the plants as
//                offsets (HppControllerParams::centralized_fc); the assets hold no reserve, the
//                plants run no compensation (strategy none) and send no reserve or droop.

#include <cstdint>

#include "core/control/asset_controller.h"
#include "core/plant_control/hpp_controller.h"
#include "core/plant_control/plant_controller.h"
#include "core/scenario/operating_point.h"
#include "core/scenario/scenario.h"

namespace hpp {

// True in the distributed architecture (see above).
bool FcInAssets(const Scenario& scenario);

// The plant's nominal model G_n = C_A1·G_A (reduced for the WT) from nominal device parameters (the real ones may
// differ: parameter-uncertainty studies change only the devices) and its C_A1 lag.
TransferFunction PlantNominalModel(const Scenario& scenario, PlantId plant);
// Plant controller parameters: strategy (kNone in centralized mode), gains (explicit or tuned),
// FROB. Throws ConfigError naming plants.<P>.pi when the tuning targets cannot be met.
PlantControllerParams PlantControllerParamsFor(const Scenario& scenario, PlantId plant);
HppControllerParams HppControllerParamsFor(const Scenario& scenario);
// Asset controller parameters at the start: the plant's asset controller spec with the FC
// settings of the scenario and the asset's share of the reserves (none in centralized mode).
AssetControllerParams AssetControllerParamsFor(const Scenario& scenario, const AssetOperatingPoint& start);

}  // namespace hpp
