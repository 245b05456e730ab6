# Paper Fig. 16a on the small test plant (3 WT, 2 PV, 2 ES): reference 0.90 pu of 20 MW,
# reserve 0.05 pu, all frequency control services on the ESS.
# Operating point: 9 MW of wind + 4.9 MW of PV stay below P* = 18 MW, so the ESS discharges about
# 4.1 MW (the paper's text speaks of charging; see benchmark_ess_only.yaml). FRR: 2/3 of
# P_FRR_set at 600 s (ramp R_FRR / 300 s).
name: benchmark_ess_only_small
description: Fig. 16a case, small plant (tests)
seed: 1
duration_s: 600
hpp:
  rating_mw: 20
  p_ref_mw: 18
  reserve_up: {ffr_mw: 0.4, fcr_mw: 0.4, frr_mw: 0.2}
  dispatch:
    up:
      ffr: [{plant: ESS}]
      fcr: [{plant: ESS}]
      frr: [{plant: ESS}]
plants:
  wpp: {count: 3, wind_speed_m_s: 12}
  spp: {count: 2, irradiance_w_m2: 800}
  ess: {count: 2}
events:
  - {at_s: 150, kind: load_step, pu: 0.05}
  - {at_s: 400, kind: agc_on}
  - {at_s: 400, kind: frr_set, p_mw: 0.2}
