# Latency experiment (issue #7, SPEC §3 R-T3, §10): the small plant in REAL-TIME mode (every node
# paced on the wall clock, injected delays are real holds in the receiving process) with a delay
# and jitter injected between the plant controllers and the assets (both directions), drawn per
# message uniformly in [T1, T2] and kept in order. The table gives, per case, the measured one-way
# latency of those links (p50/p99/max, injected mean), the loop overruns, and what the delay does
# to the rise time and to the deviation from the undelayed case.
#   hpp_launch launch/studies/latency.yaml --out runs/latency     (about 45 s of wall time per case)
study:
  name: latency
  title: "Injected delay and jitter between plant and assets in real time: latency, rise time, tracking"
  scenario: ../benchmark_wpp_ess_small.yaml
  set:
    - time.mode=realtime
    - duration_s=40
    - "events=[{at_s: 10, kind: load_step, pu: 0.05}]"
  variables:
    link:
      values:
        - "{delay_s: 0}"
        - "{uniform_delay_s: [0.05, 0.05]}"
        - "{uniform_delay_s: [0.05, 0.15], keep_order: true}"
        - "{uniform_delay_s: [0.2, 0.2]}"
        - "{uniform_delay_s: [0.2, 0.6], keep_order: true}"
      labels: [none, 50ms, 50-150ms, 200ms, 200-600ms]
      sets: ["links.plant->asset={}", "links.asset->plant={}"]
  reference: {link: none}
  latency_columns: [plant->asset, asset->plant, meter->plant, hppc->plant]
