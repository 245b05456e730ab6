# Paper Fig. 16b on the reference plant (SPEC §5): 100 MW PoC, WPP 20 x 3 MW Type 4 WTs,
# SPP 10 x 3 MW PV blocks, ESS 4 x 5 MW / 5 MWh batteries (34 assets).
# HPP reference 0.84 pu, reserve 0.10 pu: the ESS holds FFR and part of FCR, the derated WPP the
# rest of FCR and FRR. Load step +0.05 pu at 150 s; the operator starts AGC and sends P_FRR_set
# at 400 s.
#
# Operating point (issue #13 item 6). The paper's text on Fig. 16b speaks of the ESS's *charging*
# power ("the charging power of the ESS returns to the pre-event value"), so before the event the
# renewables give more than P* and the ESS absorbs the surplus. The paper gives no plant sizing or
# weather (the seed holds its text only, no figure data), so it is matched here with full sun:
# 12 m/s (above the 11.5 m/s rated speed: 3 MW per WT) and 1000 W/m2 at 25 C (the PV reference
# condition: 3 MW per block). The WPP runs derated by its FCR + FRR share (2 + 2 MW), 60 - 4 =
# 56 MW, the SPP at MPP, 30 MW, so the ESS balances to 84 MW by charging 2 MW (at 800 W/m2, 2.45 MW
# per block, it discharged 3.5 MW). Its upward headroom 20 + 2 MW covers the 6 MW it holds.
# FRR: the HPPC ramps P_FRR at R_FRR / 300 s (SPEC: full activation in 5 min, the Nordic aFRR
# limit; the paper only calls FRR slow, "in the range of tens of minutes"), so 200 s after
# P_FRR_set, at the end of the 600 s run, P_FRR = 2/3 of P_FRR_set = 1.33 MW. The run keeps
# 600 s (the SPEC's benchmark length, every performance figure in the README) instead of being
# lengthened to show the full activation at 700 s.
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
  spp: {count: 10, irradiance_w_m2: 1000}
  ess: {count: 4}
events:
  - {at_s: 150, kind: load_step, pu: 0.05}
  - {at_s: 400, kind: agc_on}
  - {at_s: 400, kind: frr_set, p_mw: 2}
