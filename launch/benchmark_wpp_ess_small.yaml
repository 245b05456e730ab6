# Paper Fig. 16b on the small test plant (3 WT, 2 PV, 2 ES): HPP reference 0.84 pu, reserve
# 0.10 pu; ESS holds FFR and part of FCR, the derated WPP the rest of FCR and FRR.
# Operating point: unlike the reference plant (benchmark_wpp_ess.yaml, whose ESS charges 2 MW as
# in the paper's text), this plant's renewables cannot reach P*: 3 x 3 MW of wind (derated by
# 0.8 MW) + 2 x 2.45 MW of PV at 800 W/m2 (2 x 3 MW even at 1000 W/m2) stay below 16.8 MW, so the
# ESS discharges about 3.7 MW. The frequency response is an increment on that operating point
# (the ES has 2 x 5 MW of headroom either way); the tests keep this plant as it is. FRR: ramp at
# R_FRR / 300 s, so P_FRR = 2/3 of P_FRR_set (0.27 MW) when the run ends at 600 s.
name: benchmark_wpp_ess_small
description: Fig. 16b case, small plant (tests)
seed: 1
duration_s: 600
hpp:
  rating_mw: 20
  p_ref_mw: 16.8
  reserve_up: {ffr_mw: 0.8, fcr_mw: 0.8, frr_mw: 0.4}
  dispatch:
    up:
      ffr: [{plant: ESS}]
      fcr: [{plant: ESS, cap_mw: 0.4}, {plant: WPP}]
      frr: [{plant: WPP}]
plants:
  wpp: {count: 3, wind_speed_m_s: 12}
  spp: {count: 2, irradiance_w_m2: 800}
  ess: {count: 2}
events:
  - {at_s: 150, kind: load_step, pu: 0.05}
  - {at_s: 400, kind: agc_on}
  - {at_s: 400, kind: frr_set, p_mw: 0.4}
