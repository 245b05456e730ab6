#pragma once
// Dispatch D of the plant controller (paper Fig. 9, SPEC §6): split the plant command u and the
// plant's reserve vectors among its N assets in proportion to what each asset can do.
//
//   weights for the setpoint:   u ≥ 0:  w_i = A_i / Σ A_j        A_i = available power (MW)
//                               u < 0:  w_i = C_i / Σ C_j        C_i = charge capability (MW,
//                                                                ≥ 0; ESS charging)
//   weights for the up reserve (P+: FFR, FCR, FRR):    A_i / Σ A_j
//   weights for the down reserve (P−):                 (A_i + C_i) / Σ (A_j + C_j)
//                               (the range an asset can move down through: from its available
//                               power to its charge limit; renewables have C_i = 0)
//   p_i = w_i·u,  P±_i = w_i·P±   (per product).
// Σ w_i = 1, so the totals are conserved: the last asset with a nonzero weight receives the
// total minus the sum of the others (exact up to one rounding).
// Zero availability: when every weight of a split is 0 (all assets at A = 0, or no charge
// capability for u < 0), the split is EQUAL (w_i = 1/N): no division by zero, totals still
// conserved, and the assets' own limits then clip what they cannot do.
// Negative or non-finite capabilities count as 0. N = 0 writes nothing.
// Inputs and outputs in MW. Does not allocate (spans supplied by the caller).

#include <span>

#include "core/control/asset_fc.h"
#include "core/plant_control/reserve_dispatch.h"

namespace hpp {

struct AssetDispatch {
  double p_setpoint_mw = 0.0;  // P*_i
  Reserve reserve_up;    // P+_i
  Reserve reserve_down;  // P−_i
};

// Writes out[i] for every asset; throws std::invalid_argument if out.size() != assets.size()
// or if u_mw or a reserve is not finite.
void DispatchProportional(double u_mw, const Reserve& reserve_up, const Reserve& reserve_down,
                          std::span<const PowerCapability> assets, std::span<AssetDispatch> out);

}  // namespace hpp
