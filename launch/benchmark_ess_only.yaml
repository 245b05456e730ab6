# Paper Fig. 16a on the reference plant: HPP reference 0.90 pu, reserve 0.05 pu, every frequency
# control service (FFR, FCR, FRR) on the ESS.
name: benchmark_ess_only
description: Fig. 16a - only the ESS provides FCSs (reference plant)
seed: 1
duration_s: 600
hpp:
  rating_mw: 100
  p_ref_mw: 90
  reserve_up: {ffr_mw: 2, fcr_mw: 2, frr_mw: 1}
  dispatch:
    up:
      ffr: [{plant: ESS}]
      fcr: [{plant: ESS}]
      frr: [{plant: ESS}]
plants:
  wpp: {count: 20, wind_speed_m_s: 12}
  spp: {count: 10, irradiance_w_m2: 800}
  ess: {count: 4}
events:
  - {at_s: 150, kind: load_step, pu: 0.05}
  - {at_s: 400, kind: agc_on}
  - {at_s: 400, kind: frr_set, p_mw: 1}
