# Paper Fig. 16b on a 120-asset plant (SPEC §10: "a 120-asset plant holds real time"): WPP 80 x 3 MW
# Type 4 WTs, SPP 30 x 3 MW PV blocks, ESS 10 x 5 MW / 5 MWh batteries; every asset uses the
# reference plant's device defaults. Same scenario as benchmark_wpp_ess.yaml: load step +0.05 pu
# at 150 s, AGC on and P_FRR_set at 400 s, same grid (defaults, 1000 MW base).
#
# Sizing: the reference plant (20 WT, 10 PV, 4 ES) has 60 + 30 + 20 = 110 MW installed behind a
# 100 MW PoC; this one has 240 + 90 + 50 = 380 MW, ratio 380/110 = 3.45. Every HPP quantity of
# the reference is scaled by 3.45 (PoC rating 345 MW instead of 345.45, so that the per-unit
# values stay exact): rating 100 -> 345 MW, p_ref 84 -> 289.8 MW (0.84 pu), reserve_up FFR 4 ->
# 13.8, FCR 4 -> 13.8, FRR 2 -> 6.9 MW (0.04/0.04/0.02 pu, 0.10 pu in all), ESS share of FCR
# (dispatch cap) 2 -> 6.9 MW, P_FRR_set 2 -> 6.9 MW (0.02 pu).
# Operating point (12 m/s, 800 W/m2, 25 C: 3 MW per WT, 2.45 MW per PV block): the WPP runs
# derated by its FCR + FRR share, 240 - 13.8 = 226.2 MW, the SPP at MPP, 73.6 MW; the ESS
# balances to p_ref, here charging about 10 MW, as the paper's text has it (the reference plant,
# at 1000 W/m2, charges 2 MW; at 800 W/m2 it would discharge 3.5 MW); its upward headroom
# 50 + 10 = 60 MW covers the 20.7 MW it holds (FFR + its FCR cap), 41 % of the ESS rating
# (reference: 30 %).
name: benchmark_wpp_ess_large
description: Fig. 16b - WPP and ESS provide FCSs (120-asset plant, 80 WT / 30 PV / 10 ES)
seed: 1
duration_s: 600
hpp:
  rating_mw: 345
  p_ref_mw: 289.8
  reserve_up: {ffr_mw: 13.8, fcr_mw: 13.8, frr_mw: 6.9}
  dispatch:
    up:
      ffr: [{plant: ESS}]
      fcr: [{plant: ESS, cap_mw: 6.9}, {plant: WPP}]
      frr: [{plant: WPP}]
plants:
  wpp: {count: 80, wind_speed_m_s: 12}
  spp: {count: 30, irradiance_w_m2: 800}
  ess: {count: 10}
events:
  - {at_s: 150, kind: load_step, pu: 0.05}
  - {at_s: 400, kind: agc_on}
  - {at_s: 400, kind: frr_set, p_mw: 6.9}
