# Every parameter of the study, grouped by stage.  Validated against
# workflow/schemas/config.schema.yaml (which documents units, ranges and the
# physics of each value, and is the one source of defaults: every value here is
# its default).  Units: tracks (1 track = 1 urad), samples of the loop's sample
# time (eq. 10: T = 68 us), Hz.

plant:                          # the synthetic servo track writer (truth)
  calibration: auto             # paper on eq. (10), generic (no pivot, no mode) on another loop
  model_file: data/paper_model.json   # the closed loop: eq. (10), as printed
  normalise_dc: false           # (eq. 10's file states the unity DC gain of the text)
  encoder_gain_offset: 1.0
  encoder_gain_variation: 0.05
  encoder_period: 56
  encoder_phase_deg: 347.1
  loop_gain: 1.0
  sensor_noise: 0.0075
  quantisation: 0.0005
  mode_freq_hz: 6800.0
  mode_zero_freq_hz: 6900.0
  mode_damping: 0.02
  pivot_freq_hz: 400.0
  pivot_breakaway: 1.5
  pivot_damping: 0.3
  pivot_reference_rms: 0.2
  loop_gain_drift: 0.0
  disturbance_rms: 0.0
  disturbance_freq_hz: 3000.0
  disturbance_damping: 0.05

identification:                 # Section III-A: pseudo-random sinusoidal injection
  n_tracks: 100
  first_track: 0
  seed: 1
  period_samples: 2048
  n_periods: 8
  n_transient: 2
  band_low_hz: 50.0
  band_high_hz: null            # 99.3 % of the loop's Nyquist frequency (7301.5 Hz)
  rms: 0.2
  phases: schroeder

fit:                            # the weighted least-squares model fit, eq. (10)
  n_poles: 7
  n_zeros: 5
  dc_constraint: true
  method: averaged
  weighting: track_scatter
  max_iterations: 200
  tolerance: 1.0e-10

trajectory:
  d: 3                          # eq. (1)

inverse:
  taylor_order: 0               # m_T of eq. (8)
  method: taylor                # the paper's; or zpetc, zmetc, npz_ignore

settling:
  window: 0.05                  # track

seeks:
  n_seeks: 1000
  kf: 49
  seed: 2
  tail_seeks: 8
  variants: [nonadaptive, adaptive_baseline, adaptive_lpf, adaptive_lpf_reset, adaptive_safe]

rls:                            # Section IV, eq. (11)-(16)
  p0: 1.0
  forgetting: 1.0
  form: square_root             # the QR (square-root) update; "covariance": eq. (14)-(16)
  regressor: absolute
  encoder_offset_tracks: 1000.0
  counts_per_track: 2000.0
  guard: none                   # not in the paper; "structural" for loops it was not tuned for
  guard_pole_radius: 0.995
  guard_zero_margin: 0.005
  guard_cancellation: 0.001
  leak: 0.0                     # not in the paper; a long-run remedy (see longrun)
  leak_seeks: 500.0
  leak_start: 500

prefilter:                      # Section V-B
  order: 2
  corner_hz: 100.0
  auto_fraction: 0.05            # corner_hz: auto -> this fraction of the loop's -3 dB bandwidth
  initial_state: rest            # the filters start at the arm's rest position

covariance_reset:               # Section V-C
  seek: 2

online_d:                       # not in the paper ([14]): adaptive_online_d's choice of d
  d_values: [2, 3, 4, 5, 6]
  from_seek: 3

acceptance:                     # not in the paper: adaptive_safe's supervisor
  rule: supervised              # or always (= adaptive_lpf_reset, a check)
  prediction: true              # a candidate must explain the last seeks (output error)
  projection: true              # an estimate that loses the structure returns to the last accepted
  window: 50                    # seeks of each branch the revert test compares
  confidence: 2.0               # z of the one-sided revert test
  probe_seeks: 10               # wait after a revert before the next try (doubles)
  min_fixed_seeks: 5            # seeks of the fixed inverse first
  band_margin: 0.3              # the prediction must settle into 0.7 of the band (2 sigma of noise)

figures:
  example_seeks: [552, 572]     # Fig. 5

longrun:                        # far more seeks than the paper's 1000 (main noise seed)
  n_seeks: 20000
  block_seeks: 2000
  variants: [adaptive_lpf, adaptive_lpf_reset, adaptive_safe]
  leak: 0.05                    # the remedy's rls.leak, run beside adaptive_lpf_reset

fidelity:                       # multi-seed calibration check
  seeds: [101, 102, 103, 104, 105, 106, 107, 108, 109, 110]

sweeps:                         # one key over a list of values, beyond the paper's point
  seeds: [101, 102, 103]
  startup_seeks: 100            # seeks 1..100 are the start-up, the rest the steady state
  studies:
    - {name: prefilter_corner, key: prefilter.corner_hz, values: [25.0, 50.0, 100.0, 200.0, 400.0]}
    - {name: trajectory_d, key: trajectory.d, values: [2, 3, 4, 5, 6]}
    - {name: taylor_order, key: inverse.taylor_order, values: [0, 1, 2, 3]}
    - {name: inverse_method, key: inverse.method, values: [taylor, zpetc, zmetc, npz_ignore]}
    - {name: covariance_reset_seek, key: covariance_reset.seek, values: [1, 2, 5, 20]}
    - {name: forgetting, key: rls.forgetting, values: [0.98, 0.99, 0.995, 1.0]}
    - {name: settling_window, key: settling.window, values: [0.02, 0.05, 0.1]}
    - {name: seek_length, key: seeks.kf, values: [49, 120]}

population:                     # drives beyond the paper's one machine
  n_drives: 300
  seed: 11
  noise_seed: 1000
  variants: [nonadaptive, adaptive_lpf_reset, adaptive_fixed_covariance, adaptive_online_d]
  chunk_drives: 150
  tracks_per_surface: 500000    # "over 500,000 single-track seeks per disk drive"
  spread:                       # relative std (normal, clipped at 3 sigma)
    dominant_freq: 0.05
    dominant_damping: 0.1
    mode_freq: 0.02
    ripple_amplitude: 0.5       # uniform, +- this fraction
    random_ripple_phase: true
    loop_gain: 0.05

sensitivity:                    # what else was tried: each scenario changes a few keys
  seeds: [101, 102]
  scenarios:
    - name: "earlier calibration: loop-gain drift -5.5 %, no pivot friction"
      plant: {pivot_freq_hz: 0.0, loop_gain_drift: -0.055}
    - name: no pivot friction
      plant: {pivot_freq_hz: 0.0}
    - name: identified at the seeks' amplitude (0.354 track rms)
      identification: {rms: 0.35355339}
    - name: identified at half the amplitude (0.1 track rms)
      identification: {rms: 0.1}
    - name: "nominal loop at the seeks' amplitude (pivot reference 0.354 track rms)"
      plant: {pivot_reference_rms: 0.35355339}
    - name: "nominal loop at the seeks' amplitude, x_b 1.2 tracks"
      plant: {pivot_reference_rms: 0.35355339, pivot_breakaway: 1.2}
    - name: pivot breaks loose later (x_b 2 tracks)
      plant: {pivot_breakaway: 2.0}
    - name: pivot breaks loose sooner (x_b 1.2 tracks)
      plant: {pivot_breakaway: 1.2}
    - name: pivot resonance 300 Hz
      plant: {pivot_freq_hz: 300.0}
    - name: pivot resonance 500 Hz
      plant: {pivot_freq_hz: 500.0}
    - name: pivot damping 0.2
      plant: {pivot_damping: 0.2}
    - name: pivot damping 0.4
      plant: {pivot_damping: 0.4}
    - name: 10 % encoder ripple
      plant: {encoder_gain_variation: 0.10}
    - name: encoder phase 167.1 deg (Fig. 5's extremes swapped)
      plant: {encoder_phase_deg: 167.1}
    - name: sensor noise 0.01 track
      plant: {sensor_noise: 0.01}
    - name: low-frequency disturbance 150 Hz, 0.01 track rms
      plant: {disturbance_rms: 0.01, disturbance_freq_hz: 150.0, disturbance_damping: 0.5}
    - name: narrowband disturbance 3 kHz, 0.005 track rms
      plant: {disturbance_rms: 0.005, disturbance_freq_hz: 3000.0}
    - name: no unmodelled structural mode
      plant: {mode_freq_hz: 0.0}
    - name: "start-up: seek-relative regressors, P0 = I in tracks"
      rls: {regressor: relative, p0: 1.0}
    - name: seek-relative regressors (P0 = 4e6 I in tracks)
      rls: {regressor: relative, p0: 4.0e+6}
    - name: "the paper's covariance form of RLS, eq. (14)-(16)"
      rls: {form: covariance}
    - name: "covariance form, seek-relative regressors (P0 = 4e6 I in tracks)"
      rls: {form: covariance, regressor: relative, p0: 4.0e+6}
    - name: "start-up: stronger prior P0 = 0.1 I (counts)"
      rls: {p0: 0.1}
    - name: "start-up: stronger prior P0 = 0.03 I (counts)"
      rls: {p0: 0.03}
    - name: "start-up: weaker prior P0 = 100 I (counts)"
      rls: {p0: 100.0}
    - name: "start-up: prefilter memories cleared at switch-on"
      prefilter: {initial_state: zero}
    - name: structural estimate guard (not in the paper)
      rls: {guard: structural}

loop_suite:                     # other closed loops, with and without the STW effects
  file: data/loop_suite.yaml    # eq. (10) and loops built from physical parameters
  loops: []                     # empty: every entry of the file
  seeds: [2, 3, 4]
  stw_effects: [false, true]
  variants: [nonadaptive, adaptive_lpf, adaptive_lpf_reset, adaptive_safe]
  corners: [study, auto]        # prefilter corners: the study's, and one from each loop's bandwidth
  slack: 0.2                    # adaptive_safe's check against the fixed inverse (samples)
