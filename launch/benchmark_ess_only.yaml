# Paper Fig. 16a on the reference plant: HPP reference 0.90 pu, reserve 0.05 pu, every frequency
# control service (FFR, FCR, FRR) on the ESS.
# Operating point (issue #13 item 6): the paper's text on Fig. 16a speaks of the ESS's charging
# power, but with this plant the renewables cannot exceed P* = 90 MW: 60 MW of wind (12 m/s, not
# derated: the ESS holds every reserve) + 24.5 MW of PV at 800 W/m2 = 84.5 MW, so the ESS
# discharges 5.5 MW; even full sun (30 MW of PV) only brings it to 0 MW, and the paper gives no
# sizing that would let it charge. Benchmark 2 (benchmark_wpp_ess.yaml, 0.84 pu) does charge, as
# in the paper. FRR ramps at R_FRR / 300 s: P_FRR = 2/3 of P_FRR_set when the run ends at 600 s.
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
