# Paper §IV-C.3 (Fig. 21): a time-varying communication delay, drawn per message uniformly in
# [0, T], in order (keep_order: a message never overtakes an earlier one, so the delay in force
# stays near T), between the plant controllers and the asset controllers, for
# T = 0, 0.1, 1, 2 s. Strategy #2 loses stability at large delays (its model-based estimate is
# computed without the delay while the setpoints arrive late); #3 stays with #1.
study:
  name: robust_delay
  title: "FROB robustness to time-varying communication delay (paper §IV-C, Fig. 21)"
  scenario: ../benchmark_wpp_ess.yaml
  set:
    - duration_s=120
    - "events=[{at_s: 20, kind: load_step, pu: 0.05}]"
    - hpp.strategy=open_loop
  variables:
    strategy:
      values: [open_loop, model_based, frob]
      sets: ["plants.wpp.strategy={}", "plants.spp.strategy={}", "plants.ess.strategy={}"]
    T_s:
      values: [0, 0.1, 1, 2]
      sets: ["links.plant->asset.uniform_delay_s=[0, {}]", "links.asset->plant.uniform_delay_s=[0, {}]",
             "links.plant->asset.keep_order=true", "links.asset->plant.keep_order=true"]
  reference: {strategy: open_loop}
