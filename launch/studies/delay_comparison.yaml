# Paper §IV-B (Fig. 17, Table I): FFR and FCR from the assets (distributed, the proposed
# architecture) against FFR and FCR computed at the HPPC and passed down as setpoint offsets
# (centralized, Fig. 15), with a communication delay T_cd between the plant controllers and the
# asset controllers (both directions). The distributed response does not depend on T_cd; the
# centralized one is slowed by the plant controller's bandwidth and then by T_cd.
# 120 s (the step at 20 s) so that the stability verdict has 3 windows of 20 s after the
# transient: measured on the reference plant, the centralized case at T_cd = 2 s overshoots
# (response peak 12.2 MW against 5.4 MW at T_cd = 0) and rings with a growing amplitude
# ("unstable" at the HPP and ESS PoC), which Table I's rise time alone does not show.
#   hpp_launch launch/studies/delay_comparison.yaml --out runs/delay_comparison
study:
  name: delay_comparison
  title: "Distributed vs centralized FFR/FCR under communication delay (paper §IV-B, Fig. 17, Table I)"
  scenario: ../benchmark_wpp_ess.yaml
  set:
    - duration_s=120
    - "events=[{at_s: 20, kind: load_step, pu: 0.05}]"
  variables:
    architecture:
      values: [distributed, centralized]
      sets: ["hpp.architecture={}"]
    T_cd_s:
      values: [0, 0.1, 1, 2]
      sets: ["links.plant->asset.delay_s={}", "links.asset->plant.delay_s={}"]
  paper:
    source: "Table I"
    metric: rise_time_s
    rows:
      - {architecture: distributed, T_cd_s: 0, value: 1.9}
      - {architecture: distributed, T_cd_s: 0.1, value: 1.9}
      - {architecture: distributed, T_cd_s: 1, value: 1.9}
      - {architecture: distributed, T_cd_s: 2, value: 1.9}
      - {architecture: centralized, T_cd_s: 0, value: 2.9}
      - {architecture: centralized, T_cd_s: 0.1, value: 2.9}
      - {architecture: centralized, T_cd_s: 1, value: 3.4}
      - {architecture: centralized, T_cd_s: 2, value: 4.6}
