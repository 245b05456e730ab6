# A measured delay margin (issue #13, beyond the paper): a constant delay T from the ESS plant
# controller to its batteries, raised until the ESS loop rings with a growing amplitude, for
# strategy #2 (model-based estimate, computed without the delay) and #3 (FROB). The HPPC runs
# open loop so that only the ESS plant loop is judged (stability_ESS: "unstable" when the
# amplitude grows by more than 1.2x per 20 s window after the step's transient).
# Measured on the reference plant (lockstep, in process): #2 is stable up to T = 1.5 s and
# unstable from T = 2 s; #3 is stable at every T up to 8 s (the small plant: #2 unstable from 4 s).
# Beside it, hpp_analyze's robust-stability test for a delay in [0, T] (M2: |1 + 1/L| > |W2| at
# every frequency, a sufficient condition, so it may only be more cautious) on the ESS loop:
# without FROB (n = 0, the loop #2 closes) it passes for T = 0.5 s (+0.20 dB), fails from T = 1 s
# (-0.02 dB at 3.1 rad/s; -0.31 dB at 1.5 rad/s for T = 2 s); with the scenario's FROB (n = 3) it
# passes for T = 2 s (+4.6 dB). So the test guarantees 0.5 s where the run finds 1.5-2 s.
# The sampled-data analysis of the ESS loop as implemented (hpp_analyze, issue #13 item 3:
# Tustin FROB, ZOH plant, 60 ms lockstep loop delay) puts the critical extra delay at 1.85 s
# without FROB and finds no critical delay up to 10 s with n = 3.
#   hpp_analyze launch/benchmark_wpp_ess.yaml --plant ess --delay 0,T --orders 0,3
#   hpp_launch launch/studies/delay_margin.yaml --out runs/delay_margin
study:
  name: delay_margin
  title: "Measured delay margin of the ESS plant loop, strategy #2 vs #3 (constant plant->asset delay)"
  scenario: ../benchmark_wpp_ess.yaml
  set:
    - duration_s=120
    - "events=[{at_s: 20, kind: load_step, pu: 0.05}]"
    - hpp.strategy=open_loop
  variables:
    strategy:
      values: [model_based, frob]
      sets: ["plants.ess.strategy={}"]
    T_s:
      values: [0, 0.5, 1, 1.5, 2, 4, 8]
      sets: ["links.plant->asset.delay_s={}"]
