# Paper §IV-C.1 (Fig. 18): strategies #1 (open_loop: ideal reference, no feedback), #2
# (model_based: P_d estimated from the FC settings and the PoC frequency) and #3 (frob) when the
# wind turbines' converter parameters δ1..δ6 sit at the lower or upper bounds of the paper's
# ranges while the controllers keep the nominal model. The HPPC runs open loop so that only the
# asset and plant controllers act (as in the paper). Upper bound: δ4 = T_cc_GSC is taken at 0.099
# instead of 0.1, because at 0.1 the DC-link voltage loop is exactly on its stability boundary
# (Kp_vc / Ki_vc = 0.1) and rings forever in the device model.
study:
  name: robust_params
  title: "FROB robustness to WT converter parameter uncertainty (paper §IV-C, Fig. 18)"
  scenario: ../benchmark_wpp_ess.yaml
  set:
    - duration_s=60
    - "events=[{at_s: 20, kind: load_step, pu: 0.05}]"
    - hpp.strategy=open_loop
  variables:
    strategy:
      values: [open_loop, model_based, frob]
      sets: ["plants.wpp.strategy={}", "plants.spp.strategy={}", "plants.ess.strategy={}"]
    bounds:
      values:
        - "{t_cc_msc_s: 0.001, kp_pc_msc: 0.05, ki_pc_msc: 5.0, t_cc_gsc_s: 0.001, kp_vc_gsc: 7.5, ki_vc_gsc: 75.0}"
        - "{t_cc_msc_s: 0.1, kp_pc_msc: 0.15, ki_pc_msc: 15.0, t_cc_gsc_s: 0.099, kp_vc_gsc: 22.5, ki_vc_gsc: 225.0}"
      labels: [lower, upper]
      sets: ["plants.wpp.wt={}"]
  reference: {strategy: open_loop}
  deviation_meter: wpp
