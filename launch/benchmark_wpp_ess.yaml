# Paper Fig. 16b on the reference plant (SPEC §5): 100 MW PoC, WPP 20 x 3 MW Type 4 WTs,
# SPP 10 x 3 MW PV blocks, ESS 4 x 5 MW / 5 MWh batteries (34 assets).
# HPP reference 0.84 pu, reserve 0.10 pu: the ESS holds FFR and part of FCR, the derated WPP the
# rest of FCR and FRR. Load step +0.05 pu at 150 s; the operator starts AGC and sends P_FRR_set
# at 400 s.
name: benchmark_wpp_ess
description: Fig. 16b - WPP and ESS provide FCSs (reference plant)
seed: 1
duration_s: 600
hpp:
  rating_mw: 100
  p_ref_mw: 84
  reserve_up: {ffr_mw: 4, fcr_mw: 4, frr_mw: 2}
  dispatch:
    up:
      ffr: [{plant: ESS}]
      fcr: [{plant: ESS, cap_mw: 2}, {plant: WPP}]
      frr: [{plant: WPP}]
plants:
  wpp: {count: 20, wind_speed_m_s: 12}
  spp: {count: 10, irradiance_w_m2: 800}
  ess: {count: 4}
events:
  - {at_s: 150, kind: load_step, pu: 0.05}
  - {at_s: 400, kind: agc_on}
  - {at_s: 400, kind: frr_set, p_mw: 2}
