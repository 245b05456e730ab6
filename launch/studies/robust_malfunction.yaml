# Paper §IV-C.2 (Fig. 20): an FC malfunction of 0 %, 25 % or 50 % of all assets, unknown to the
# plant controllers (only the diagnostics topic shows it). Strategy #2 keeps estimating the FC
# response of every asset and over-compensates; #3 (FROB) estimates what the assets really do and
# stays with #1. HPPC open loop, as in the paper's robustness studies.
study:
  name: robust_malfunction
  title: "FROB robustness to unknown FC malfunction (paper §IV-C, Fig. 20)"
  scenario: ../benchmark_wpp_ess.yaml
  set:
    - duration_s=60
    - hpp.strategy=open_loop
  variables:
    strategy:
      values: [open_loop, model_based, frob]
      sets: ["plants.wpp.strategy={}", "plants.spp.strategy={}", "plants.ess.strategy={}"]
    malfunction:
      values: [0, 0.25, 0.5]
      sets: ["events=[{at_s: 0, kind: fc_malfunction, plant: all, fraction: {}}, {at_s: 20, kind: load_step, pu: 0.05}]"]
  reference: {strategy: open_loop}
