# A small study for the end-to-end test: few tracks, few seeks.
identification:
  n_tracks: 12
  period_samples: 1024
  n_periods: 3
seeks:
  n_seeks: 60
figures:
  example_seeks: [20, 40]
longrun:
  n_seeks: 400
  block_seeks: 100
rls:
  leak_start: 200               # < longrun.n_seeks, or the long run's remedy never acts
fidelity:
  seeds: [101, 102]
sweeps:
  seeds: [101, 102]
  startup_seeks: 20
  studies:
    - {name: prefilter_corner, key: prefilter.corner_hz, values: [50.0, 100.0, 200.0]}
    - {name: trajectory_d, key: trajectory.d, values: [3, 4]}
    - {name: taylor_order, key: inverse.taylor_order, values: [0, 1]}
    - {name: inverse_method, key: inverse.method, values: [taylor, zpetc, zmetc, npz_ignore]}
population:
  n_drives: 6
  chunk_drives: 4
loop_suite:                     # a loop file and a built loop, without the STW effects
  loops: [paper_eq10, noncollocated_50us]
  seeds: [2]
  stw_effects: [false]
