$schema: "https://json-schema.org/draft/2020-12/schema"
title: Configuration of the adaptive-inverse settling study
description: >
  Every parameter of the pipeline, grouped by stage.  Units: positions in
  tracks (1 track = 1 urad on the STW), time in samples of the closed loop's
  sample time T (read from plant.model_file; the paper's T = 68 us, Nyquist
  7352.9 Hz), frequencies in Hz.  Every frequency is checked against the
  loop's Nyquist frequency before any job runs.  Unknown keys are errors.
  These defaults are the one source of defaults: the library's dataclasses
  and functions take theirs from this file (adaptive_inverse.config.defaults).
type: object
additionalProperties: false
properties:
  plant:
    description: The synthetic servo track writer that stands in for the hardware.
    type: object
    additionalProperties: false
    default: {}
    properties:
      calibration:
        description: >
          Which synthetic STW the loop of model_file becomes.  paper: the drive
          calibrated against the paper's figures, with the Dahl pivot friction
          (pivot_*) and the unmodelled structural mode (mode_*) as these keys
          give them.  generic: the pivot friction and the structural mode are
          off (pivot_freq_hz and mode_freq_hz used as 0: they were calibrated
          for eq. (10)'s drive and its sample time), and the sensitivity
          scenarios that change them step aside; the encoder ripple, sensor
          noise, quantisation and disturbance stay as configured (every STW has
          them).  auto (default): paper when model_file is eq. (10), generic for
          any other loop.  Whatever it resolves to, the paper's "Scope" section
          lists what was adapted to the loop and which studies stepped aside,
          and why (adaptive_inverse.pipeline.scope).
        enum: [auto, paper, generic]
        default: auto
      model_file:
        description: >
          The closed loop H_CL = B/A the synthetic STW is built on: a JSON file,
          either {"num": [...], "den": [...], "dt": seconds} (coefficients in
          descending powers of z, as python-control and scipy.signal take them)
          or the factored form of data/paper_model.json (eq. 10 as printed).
          Its order and sample time set everything else (the fit orders go in
          fit.n_poles / fit.n_zeros).  It must be stable, strictly proper
          (a sampled loop has at least one sample of delay) and finite.
          A relative path is looked up in the working directory, then in the
          workflow's own directory (so that, used as a Snakemake module, the
          default names the loop shipped with the workflow).  The encoder
          ripple, noise, quantisation, unmodelled mode and disturbance below
          apply on top of it.
        type: string
        minLength: 1
        default: data/paper_model.json
      normalise_dc:
        description: >
          Rescale the loop's numerator so that H_CL(1) = 1.  A loop with
          integral action has exactly unity DC gain; a file whose DC gain
          differs is kept as it is unless this is true (the factor is written
          to the identification log).  A file may also state the DC gain its
          rounded coefficients stand for ("stated": {"dc_gain": 1}, as the
          paper's text does for eq. 10), which is then honoured.
        type: boolean
        default: false
      encoder_gain_offset:
        description: >
          Mean optical-encoder gain k0 (dimensionless).  1 = calibrated
          encoder: the loop then is exactly the DC-normalised eq. (10) on average.
        type: number
        exclusiveMinimum: 0
        maximum: 2
        default: 1.0
      encoder_gain_variation:
        description: >
          Amplitude delta of the periodic encoder-gain fluctuation
          k(x) = k0 + delta sin(2 pi x / 56) (Section III-A: the optical
          grating's fringe spacing modulates the gain).  Calibrated: 0.05
          (+-5 %, a typical interpolation-gain ripple of an optical encoder).
          It gives the 56-track periodicity of t_s (Fig. 4) while the
          closed-loop magnitude moves by about +-0.1 at 1 kHz and much less
          at 100 and 3000 Hz, so the 100 FRFs of Fig. 2 nearly coincide and
          Fig. 3's fluctuation peaks near the 1 kHz bandwidth.  (0.10 alone,
          without gain drift, also matches the t_s spread but gives no
          average overshoot and twice the Fig. 3 fluctuation.)
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.05
      encoder_period:
        description: >
          Period of the encoder-gain fluctuation in tracks (56, Section III-A).
          At least 2: the seeks visit one track each, and a shorter period
          aliases onto a longer one (Nyquist in tracks).
        type: number
        minimum: 2
        default: 56
      encoder_phase_deg:
        description: >
          Phase (degrees) of the encoder-gain fluctuation at track 0,
          k(x) = k0 + delta sin(2 pi x / 56 + phase): where the grating's fringe
          pattern starts relative to the first track.  It shifts which seeks
          fall on the low-gain half of the cycle; a population of drives
          (population.*) draws it per drive.  347.1: Fig. 5's seeks 552 and
          572 are "near the extremes of the periodic variation" (Section
          III-B); this phase puts the gain's minimum at track 548 and its
          maximum at 576, 4 tracks from each (the text does not say which
          extreme is which; 167.1 swaps them).
        type: number
        minimum: -360
        maximum: 360
        default: 347.1
      loop_gain:
        description: >
          Gain of the loop (VCM torque constant times power-amplifier gain)
          relative to the loop of plant.model_file: multiplies L = B/(A - B),
          during identification and seeks alike (unlike loop_gain_drift).
          1 = the file's loop.  A population of drives (population.*) draws it
          per drive: torque constants spread by a few percent across a batch.
        type: number
        exclusiveMinimum: 0
        maximum: 2
        default: 1.0
      sensor_noise:
        description: >
          Standard deviation of white position-sensor noise (track), fed back
          by the loop.  0.0075 track = 7.5 nrad, i.e. 15 encoder counts of
          0.5 nrad: electronic and mechanical measurement noise of a precision
          optical encoder well above its resolution.  With it the seemingly
          random large t_s of Fig. 4 appear (noise pushing near-boundary
          trajectories across the 5 % band).
        type: number
        minimum: 0
        maximum: 0.1
        default: 0.0075
      quantisation:
        description: Encoder resolution (track); 0.5 nrad = 5e-4 track (Section III-A). 0 disables.
        type: number
        minimum: 0
        maximum: 0.05
        default: 0.0005
      mode_freq_hz:
        description: >
          Poles of an unmodelled structural mode in the loop (Hz); 0
          disables it.  A lightly damped arm/suspension mode at 6.8 kHz (antiresonance 6.9 kHz), above
          the 5.3 kHz mode that eq. (10) does capture: dynamics a 7th-order
          model cannot represent.
        type: number
        minimum: 0
        default: 6800.0
      mode_zero_freq_hz:
        description: Zeros of the structural mode (Hz), the antiresonance paired with it.
        type: number
        exclusiveMinimum: 0
        default: 6900.0
      mode_damping:
        description: Damping ratio of the structural mode's poles and zeros.
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.02
      pivot_freq_hz:
        description: >
          Pre-sliding resonance of the actuator on its pivot bearing (Hz) at
          vanishing motion, f0 = sqrt(sigma0/m)/2pi; 0 disables the pivot
          friction.  A preloaded ball-bearing pivot does not slide under tiny
          motions: its balls roll elastically and the bearing acts as a spring
          of stiffness sigma0 (Dahl friction), which puts a resonance of a
          few hundred hertz under the rigid body (HDD and STW actuators show
          it below about 500 Hz in small-signal measurements).  As the motion
          grows the bearing breaks loose and the spring softens (its describing
          function, plant.dahl_describing_function).  So the 0.2-track
          identification sees a stiffer pivot than a 1-track seek: the loop
          during seeks has a lower gain near the bandwidth than the identified
          model, and a lightly damped low-frequency dipole that the
          fixed inverse does not cancel.  This is the paper's "misidentification
          of the dominant 2nd-order dynamics" (Section III-B): the average
          trajectory's low-frequency overshoot (Fig. 5) and slow tails that
          sensor noise pushes across the band at scattered late samples
          (Fig. 4's large t_s up to 38).  The adaptive runs identify the
          loop during the seeks.  Calibrated with pivot_breakaway against
          the nonadaptive mean and worst seek.
        type: number
        minimum: 0
        default: 400.0
      pivot_breakaway:
        description: >
          Dahl break-away displacement x_b = F_c/sigma0 of the pivot friction
          (track = urad of arm rotation): the motion over which the bearing
          goes from sticking (a spring) to sliding (Coulomb friction F_c).
          For a motion of amplitude A the pivot's stiffness is
          sigma0 g(A/x_b), g = 1 for A << x_b; a 1-track seek counts as
          A = 0.5 track, the identification as sqrt(2) x its rms.  About one
          track: ball-bearing pre-sliding displacements are of the order of
          a micrometre at the balls, a few urad of arm rotation.  At least
          1e-4 track: below, the bearing slides over every motion of the
          study (A/x_b > 5000 at a seek: Coulomb friction, which smaller
          values do not change) and the describing function's quadrature
          leaves its accuracy (g < 0 beyond A/x_b ~ 1e7).
        type: number
        minimum: 1.0e-4
        default: 1.5
      pivot_damping:
        description: >
          Viscous damping ratio of the pre-sliding resonance (the bearing's
          grease); the friction's own hysteresis loss adds eta(A)/2.
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.3
      pivot_reference_rms:
        description: >
          Injection rms (track) of the identification that gave plant.model_file's
          loop: the loop is that file's at this motion, and differs from it at
          any other (identification.rms, the seeks).  0.2 track: the default
          identification.rms.  The paper does not state the amplitude of its
          "pseudo-random sinusoidal injection" (Section III-A); a low-level
          identification well below a track is what such an experiment uses.
          At most 10 track, as identification.rms.
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.2
      loop_gain_drift:
        description: >
          Relative change of the loop gain during the seek runs with respect
          to the identification experiment (e.g. a VCM torque constant that
          falls as the coil heats).  0 = none.  It was the earlier
          calibration (-0.055) of the fixed inverse's degradation; it is not
          the default because 5.5 % of torque is not credible for 1-track
          seeks, and because a frequency-flat loss leaves the t_s
          distribution bimodal (the paper's calibration section measures it;
          the sensitivity study keeps it as a scenario).
        type: number
        exclusiveMinimum: -0.5
        exclusiveMaximum: 0.5
        default: 0.0
      disturbance_rms:
        description: >
          RMS (track) of an optional narrowband output disturbance (disk
          flutter / windage); 0 disables it (the default: not needed to
          reproduce the paper).
        type: number
        minimum: 0
        maximum: 0.1
        default: 0.0
      disturbance_freq_hz:
        description: Centre frequency of the narrowband disturbance (Hz).
        type: number
        exclusiveMinimum: 0
        default: 3000.0
      disturbance_damping:
        description: Damping ratio of the disturbance's resonance (bandwidth).
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.05
  identification:
    description: Section III-A, pseudo-random sinusoidal injection at n_tracks tracks 1 track apart.
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_tracks: {type: integer, minimum: 2, maximum: 10000, default: 100, description: Number of tracks identified (100 in the paper).}
      first_track: {type: integer, minimum: 0, default: 0, description: First identified track.}
      seed: {type: integer, minimum: 0, default: 1, description: Seed of the identification noise streams.}
      period_samples: {type: integer, minimum: 64, maximum: 65536, default: 2048, description: "Samples per multisine period (frequency resolution 1/(period T))."}
      n_periods: {type: integer, minimum: 2, maximum: 1000, default: 8, description: Steady-state periods averaged (>= 2 for a variance estimate).}
      n_transient: {type: integer, minimum: 0, maximum: 100, default: 2, description: Periods discarded as transient.}
      band_low_hz: {type: number, exclusiveMinimum: 0, default: 50.0, description: "Lowest excited frequency (Hz), below band_high_hz."}
      band_high_hz:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: >
          Highest excited frequency (Hz), below the loop's Nyquist frequency.
          null (default): 99.3 % of Nyquist, which follows the loop's sample
          time (7301.5 Hz at the paper's T = 68 us; the line set equals that
          of 7300 Hz with 2048-sample periods).
      rms:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.2
        description: >
          RMS of the injected reference (track).  0.2 track: small against the
          1-track seeks (the paper does not state its own amplitude), yet each
          of the ~900 excited lines then carries about
          0.01 track, so the 56-track variation of |H| near 1 kHz (about +-0.1)
          stands well above the noise in Fig. 3 (at 0.05 track the line-by-line
          noise is as large as the variation).
      phases: {enum: [schroeder, random], default: schroeder, description: Multisine phases.}
  fit:
    description: Weighted least-squares (Sanathanan-Koerner) fit of the closed-loop model, eq. (10).
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_poles: {type: integer, minimum: 1, maximum: 20, default: 7, description: "Model order n of the fit and of the RLS estimate (eq. 6, 12-13); the paper: 7."}
      n_zeros: {type: integer, minimum: 0, maximum: 19, default: 5, description: "Number of zeros m (< n) of the fit and of the RLS estimate (eq. 3, 13); relative degree p = n - m; the paper: 5."}
      dc_constraint: {type: boolean, default: true, description: Constrain the fit to unity DC gain.}
      method: {enum: [averaged, pooled], default: averaged, description: "Fit the track-averaged FRF (robust) or all tracks pooled (can diverge: a pole walks to the unit circle; the fit then stops with an error)."}
      weighting:
        enum: [track_scatter, measurement, uniform]
        default: track_scatter
        description: >
          Weights of the averaged fit: the inverse scatter of the tracks about
          their mean (noise plus position-dependent dynamics: how well one
          model can describe all data sets at each line), the inverse
          measurement variance, or uniform.  With measurement weights the
          fit trusts lines where the tracks disagree and its NMP zeros move
          about 0.02 from eq. (10).
      max_iterations: {type: integer, minimum: 1, maximum: 1000, default: 200, description: "Sanathanan-Koerner iterations at most.  eq. (10) converges in about 10; a loop with slow or lightly damped dynamics converges linearly and may need 100 or more (a 6/4 loop with two NMP zeros: 0.7 % change left after 30)."}
      tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 1.0e-10, description: Relative parameter change that stops the iteration.}
  trajectory:
    description: >
      The desired output y_d of every single-track seek (Section II, eq. 1).
    type: object
    additionalProperties: false
    default: {}
    properties:
      d: {type: integer, minimum: 1, maximum: 24, default: 3, description: "Half-length d of the bang-bang y_d of eq. (1), samples (the paper: 3)."}
  inverse:
    description: >
      The NMP inverse of the model (Section II): a zero-order Taylor series of the NMP factor's inverse, eq. (5)-(9).
    type: object
    additionalProperties: false
    default: {}
    properties:
      taylor_order: {type: integer, minimum: 0, maximum: 10, default: 0, description: "Order m_T of the Taylor NMP inverse, eq. (8) (the paper: 0)."}
      method:
        enum: [taylor, zpetc, zmetc, npz_ignore]
        default: taylor
        description: >
          The NMP inverse of every run, fixed and adaptive (each adaptive estimate is
          re-inverted with it): taylor, the paper's eq. (7)-(8) of order taylor_order;
          zpetc, Tomizuka's zero phase error tracking controller (zero phase error,
          magnitude error); zmetc, the zero magnitude error tracking controller (the
          NMP zeros mirrored inside the unit circle: an all-pass, phase error only);
          npz_ignore, the NMP zeros dropped and their DC gain kept (identical to the
          zero-order Taylor inverse).  Compared in results/tables/inverse_comparison.csv.
  settling:
    description: >
      The settling time t_s of a seek: the first sample after which the measured position stays within the band 1 +- window (track) until k_f.
    type: object
    additionalProperties: false
    default: {}
    properties:
      window: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.05, description: Half-width w of the settling band (track).}
  seeks:
    description: >
      The runs of consecutive single-track seeks (Sections III-B, IV, V): seek i moves from track i-1 to track i.
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_seeks: {type: integer, minimum: 1, maximum: 1000000, default: 1000, description: Consecutive single-track seeks per run.}
      kf: {type: integer, minimum: 8, maximum: 10000, default: 49, description: "Final sample k_f of each seek (kf+1 samples per seek; must exceed n)."}
      seed: {type: integer, minimum: 0, default: 2, description: Seed of the seek runs' noise stream (the same for every variant).}
      tail_seeks: {type: integer, minimum: 1, maximum: 100, default: 8, description: How many seeks each seek's r contribution is carried.}
      variants:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [nonadaptive, adaptive_baseline, adaptive_lpf, adaptive_lpf_reset, adaptive_safe]}
        default: [nonadaptive, adaptive_baseline, adaptive_lpf, adaptive_lpf_reset, adaptive_safe]
        description: >
          The variants run: the fixed inverse of the fitted model (Section III-B), baseline
          RLS (V-A), RLS with low-pass prefilters (V-B) and with covariance resetting as
          well (V-C); and this study's adaptive_safe (V-C's with supervised acceptance, see
          acceptance).
  rls:
    description: Section IV, eq. (11)-(16).
    type: object
    additionalProperties: false
    default: {}
    properties:
      p0:
        description: >
          P0 = p0 I, in units of 1/regressor^2.  The paper's P(1,6) = I is a
          weak prior only with regressors in encoder counts (I in counts =
          4e6 I in tracks).
        type: number
        exclusiveMinimum: 0
        default: 1.0
      forgetting: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0, description: "Forgetting factor lambda in (0, 1] (the paper: 1). Its memory 1/(1 - lambda) samples must hold at least the n + m + 1 parameters RLS estimates (checked with the fit's orders: lambda >= 0.923 for the 7/5 fit)."}
      form:
        description: >
          The RLS arithmetic (not stated by the paper beyond its equations):
          square_root, the per-seek square-root least-squares update (a QR of
          the seek's regressors stacked under R, R^T R = P^-1; this study's
          choice); covariance, the paper's per-sample eq. (14)-(16).  Both
          minimise the same cost; they differ in round-off, which absolute
          encoder counts (regressors of ~2e6) make large for the covariance
          form.  The sensitivity scenarios measure both forms with both
          regressors.  The population (batched drives) runs either.
        enum: [square_root, covariance]
        default: square_root
      regressor:
        description: >
          absolute: encoder counts from an origin encoder_offset_tracks away, as
          the STW logs them (reproduces the baseline failure of Fig. 8);
          relative: tracks from the seek start.
        enum: [absolute, relative]
        default: absolute
      encoder_offset_tracks:
        description: >
          Distance (tracks) from the encoder origin to the seek region.  1000
          tracks (1 mrad of arm rotation): the seeks of a servo-writing pass sit
          far from the absolute encoder's zero.
        type: number
        minimum: 0
        maximum: 1.0e+5
        default: 1000.0
      counts_per_track: {type: number, minimum: 1, maximum: 1.0e+6, default: 2000.0, description: "Encoder counts per track (1 urad / 0.5 nrad = 2000). From 1 to 1e6: an encoder resolves a track into at least one count, and 1e6 counts (a micro-track) is finer than a servo encoder resolves (at 1e-300 the squared regressors underflow to 0, at 1e300 they overflow)."}
      guard:
        description: >
          Check each new estimate before inverting it (not in the paper: none).
          structural: keep the held inverse when the estimate has a pole with
          |p| >= guard_pole_radius, a zero within guard_zero_margin of the unit
          circle, or a pole-zero pair closer than guard_cancellation.  Such an
          estimate claims an undamped mode, an inverse pole that barely decays
          (or an NMP count that flips from seek to seek), or a nearly cancelled
          pair the data cannot identify.  Measured on an HDD-like loop with a
          slow integrator dipole (docs/internals.md).
        enum: [none, structural]
        default: none
      guard_pole_radius: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.995, description: "structural guard: largest admissible pole modulus of an estimate."}
      guard_zero_margin: {type: number, minimum: 0, maximum: 0.5, default: 0.005, description: "structural guard: smallest admissible distance | |z| - 1 | of an estimate's zeros from the unit circle."}
      guard_cancellation: {type: number, minimum: 0, maximum: 0.5, default: 0.001, description: "structural guard: smallest admissible distance between a pole and a zero of an estimate."}
      leak:
        description: >
          Leakage of the estimate (not in the paper: 0, off).  After every seek
          from leak_start on, theta-hat moves this fraction towards its
          exponential average over leak_seeks seeks.  With covariance resetting
          P never shrinks, so every seek's noise moves theta-hat by the same
          amount and, far from the encoder origin, the settling time slowly
          degrades over tens of thousands of seeks; a small leak averages that
          jitter out while a 56-seek variation still gets through (the
          long-run study).
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.0
      leak_seeks: {type: number, minimum: 1, default: 500.0, description: "Time constant (seeks) of the average the leak pulls towards."}
      leak_start: {type: integer, minimum: 1, default: 500, description: "First seek the leak acts after (the start-up estimates are not averaged in)."}
  prefilter:
    description: Section V-B, Butterworth low-pass prefilters on r and y.
    type: object
    additionalProperties: false
    default: {}
    properties:
      order: {type: integer, minimum: 1, maximum: 8, default: 2, description: Filter order.}
      corner_hz:
        anyOf:
          - {type: number, exclusiveMinimum: 0}
          - {const: auto}
        default: 100.0
        description: >
          Corner frequency (Hz), below the loop's Nyquist frequency; the paper's 100 Hz is
          eq. (10)'s.  auto (not in the paper): a design taken from the loop,
          prefilter.auto_fraction times the -3 dB bandwidth of the closed loop of
          plant.model_file (what the identification's FRF measures), resolved once for the
          study before any job (the report's scope notes give the value); a sweep or a
          sensitivity scenario gives numbers.
      auto_fraction:
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.05
        description: >
          corner_hz auto: the corner as a fraction of the closed loop's -3 dB bandwidth.
          0.05 puts eq. (10)'s corner at 86 Hz (the paper's 100 Hz is 0.058 of its 1.72 kHz);
          the loop suite measures auto against the fixed corner on every loop
          (results/tables/loop_suite.csv, column corner).
      initial_state:
        description: >
          The filters' memories when adaptation is switched on.  rest: they hold
          the arm's position at rest before the first seek (the steady state of
          the filters, scipy.signal.lfilter_zi).  zero: cleared, as a real-time
          implementation that zeroes its filter memories would have it; the
          first seek's absolute reading (rls.encoder_offset_tracks x
          counts_per_track, 2e6 counts) then enters both filters as a step.
          Not stated in the paper; the start-up study measures both.
        enum: [rest, zero]
        default: rest
  covariance_reset:
    description: Section V-C.
    type: object
    additionalProperties: false
    default: {}
    properties:
      seek: {type: integer, minimum: 1, default: 2, description: "P at the start of every later seek is preloaded to P at the end of this seek."}
  online_d:
    description: >
      Not in the paper (its reference [14]): the variant adaptive_online_d, adaptive_lpf_reset
      whose trajectory d (eq. 1) is chosen after every seek from the estimate: each candidate
      d is tried on the estimate and its own inverse (the ideal response, eq. 9), and the
      next seek uses the smallest d whose predicted settling is shortest
      (adaptive_inverse.method.online_d).  A small d asks for a fast move and a large r.
    type: object
    additionalProperties: false
    default: {}
    properties:
      d_values:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 24}
        default: [2, 3, 4, 5, 6]
        description: "The d values a seek may use (samples; the sweep of trajectory.d covers the same)."
      from_seek: {type: integer, minimum: 2, default: 3, description: "The first seek whose d is chosen (the seeks before it use trajectory.d; the default starts after the covariance-reset seek)."}
  acceptance:
    description: >
      Not in the paper: the rule of the variant adaptive_safe (adaptive_lpf_reset whose
      estimates are held only while the evidence says they are no worse than the fixed
      inverse of the identified model; adaptive_inverse.method.acceptance).  After each seek the new
      estimate must pass a structure gate (the identified model's number of NMP zeros, no
      more nearly cancelled pole-zero pairs than it within rls.guard_cancellation, every pole
      inside rls.guard_pole_radius); the adaptive branch reverts to the fixed inverse when
      the mean settling time of its last `window` seeks exceeds the fixed inverse's by more
      than confidence * max(std, 0.5 sample) * sqrt(1/n_A + 1/n_F).
    type: object
    additionalProperties: false
    default: {}
    properties:
      rule:
        enum: [supervised, always]
        default: supervised
        description: >
          supervised: the rule above; always: every estimate accepted from the first seek
          on, which is adaptive_lpf_reset bit for bit (a check, not a method).
      prediction:
        type: boolean
        default: true
        description: >
          The prediction gate: a candidate must explain the last seek (its output error on
          the measured r and y, added to its ideal response, eq. 9, must settle sooner than
          the fixed inverse's measured mean) before it is held.  false: the structure gate
          and the measured revert test only.
      projection:
        type: boolean
        default: true
        description: >
          When the RLS estimate fails the structure gate after an estimate was accepted, it
          is returned to the last accepted estimate (parameter projection onto the models
          with the identified structure); false: RLS runs untouched.
      window: {type: integer, minimum: 1, maximum: 10000, default: 50, description: "Seeks of each branch (at most) whose settling times the revert test compares."}
      confidence: {type: number, minimum: 0, maximum: 10, default: 2.0, description: "z of the one-sided revert test: larger holds a worse adaptive inverse longer, smaller reverts on noise."}
      probe_seeks: {type: integer, minimum: 1, maximum: 100000, default: 10, description: "Seeks after a revert before the adaptive branch is tried again; the wait doubles at every revert."}
      min_fixed_seeks: {type: integer, minimum: 1, maximum: 10000, default: 5, description: "Seeks the fixed inverse runs first, so that the revert test has its statistics."}
      band_margin:
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.3
        description: >
          Fraction of the settling band (settling.window) the prediction gate leaves free: a
          candidate's predicted seek must settle into (1 - band_margin) * window.  0.3 is two
          standard deviations of the paper's sensor noise (2 * 0.0075 = 0.015 track of the
          0.05-track band), so that the next seek's noise does not carry a prediction that
          settled at the band's edge out of it (0: the band itself; larger holds the fixed
          inverse more often).
  figures:
    description: >
      Choices of what the figures show (not of what is computed).
    type: object
    additionalProperties: false
    default: {}
    properties:
      example_seeks:
        type: array
        items: {type: integer, minimum: 1}
        default: [552, 572]
        description: Individual seeks drawn in Fig. 5 (1-based).
  longrun:
    description: >
      The long-run study: the adaptive variants over many more seeks than the
      paper's 1000 on the main noise seed, with and without leakage, reported
      in blocks of block_seeks seeks.
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_seeks: {type: integer, minimum: 2, maximum: 200000, default: 20000, description: "Seeks per long run."}
      block_seeks: {type: integer, minimum: 1, default: 2000, description: "Seeks per block of the long-run table and figure."}
      variants:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [adaptive_lpf, adaptive_lpf_reset, adaptive_safe]}
        default: [adaptive_lpf, adaptive_lpf_reset, adaptive_safe]
        description: The adaptive variants run long.
      leak: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05, description: "rls.leak of the long run's remedy (adaptive_lpf_reset with leakage)."}
  fidelity:
    description: >
      The fidelity table: each of the paper's behaviours as a metric, averaged over these noise seeds (each with its own identification, fit and seek noise) and checked against its band in data/fidelity_targets.csv.
    type: object
    additionalProperties: false
    default: {}
    properties:
      seeds:
        type: array
        items: {type: integer, minimum: 0}
        minItems: 1
        uniqueItems: true
        default: [101, 102, 103, 104, 105, 106, 107, 108, 109, 110]
        description: Noise seeds of the multi-seed fidelity runs.
  sweeps:
    description: >
      Parameter sweeps beyond the paper's one operating point: each study sets one
      key of the seeks (trajectory, inverse, settling, rls, prefilter or
      covariance_reset) to each of its values and reruns every variant that reads
      it, on the sweep seeds, with the main identification and fit.  Each value is
      one job (results/sweeps/{name}/{value}.csv); results/tables/sweeps/{name}.csv
      and the figure report the start-up and the steady state separately.
    type: object
    additionalProperties: false
    default: {}
    properties:
      seeds:
        type: array
        items: {type: integer, minimum: 0}
        minItems: 1
        uniqueItems: true
        default: [101, 102, 103]
        description: Noise seeds of every sweep point (the spread over them is reported).
      startup_seeks:
        type: integer
        minimum: 1
        default: 100
        description: >
          Seeks 1..startup_seeks are the start-up (the adaptive estimates still
          converging, Fig. 11 and 13); the rest is the steady state.  Must be below
          seeks.n_seeks.
      studies:
        type: array
        description: >
          The sweeps, each a name (used in paths), a key (section.name) and its
          values.  Each value is checked as the key itself is.  Of seeks only kf
          may be swept.
        default:
          - {name: prefilter_corner, key: prefilter.corner_hz, values: [25.0, 50.0, 100.0, 200.0, 400.0]}
          - {name: trajectory_d, key: trajectory.d, values: [2, 3, 4, 5, 6]}
          - {name: taylor_order, key: inverse.taylor_order, values: [0, 1, 2, 3]}
          - {name: inverse_method, key: inverse.method, values: [taylor, zpetc, zmetc, npz_ignore]}
          - {name: covariance_reset_seek, key: covariance_reset.seek, values: [1, 2, 5, 20]}
          - {name: forgetting, key: rls.forgetting, values: [0.98, 0.99, 0.995, 1.0]}
          - {name: settling_window, key: settling.window, values: [0.02, 0.05, 0.1]}
          - {name: seek_length, key: seeks.kf, values: [49, 120]}
        items:
          type: object
          additionalProperties: false
          required: [name, key, values]
          properties:
            name: {type: string, pattern: "^[a-z][a-z0-9_]*$"}
            key: {type: string}
            values:
              type: array
              minItems: 1
              items: {type: [number, integer, boolean, string]}
  population:
    description: >
      A population of drives beyond the paper's one machine (its Introduction:
      "if we choose a fixed y_d that every unit in the HDD population is
      capable of tracking, we would be sacrificing performance on many
      units").  Every drive is the plant section's STW with its own dominant
      second-order dynamics (the closed-loop pole pair nearest the bandwidth),
      structural-mode frequency, encoder-ripple amplitude and phase and loop
      gain; drive 0 is the plant itself.  Each drive runs the nonadaptive
      inverse of the model fitted to the nominal drive (the main fit: a line
      identifies one reference unit and designs once) and the adaptive
      variants, all drives of a chunk simulated at once.
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_drives:
        description: >
          Number of drives (drive 0 the nominal one).  At least 3: the paper's
          section ranks the drives' parameters against their settling times
          (Spearman), which over one drive is undefined and over two is +-1
          whatever the drives.
        type: integer
        minimum: 3
        maximum: 100000
        default: 300
      seed:
        description: >
          Seed of the drive draws.  Drive i's parameters depend on the seed and i
          only, so more drives keep the first ones.
        type: integer
        minimum: 0
        default: 11
      noise_seed:
        description: Drive i's noise seed is noise_seed + i, the same in every variant.
        type: integer
        minimum: 0
        default: 1000
      variants:
        description: >
          The runs of every drive: nonadaptive (the reference of the time saved)
          and at least one adaptive variant.
        type: array
        items: {enum: [nonadaptive, adaptive_baseline, adaptive_lpf, adaptive_lpf_reset, adaptive_fixed_covariance, adaptive_online_d]}
        minItems: 2
        uniqueItems: true
        contains: {const: nonadaptive}
        default: [nonadaptive, adaptive_lpf_reset, adaptive_fixed_covariance, adaptive_online_d]
      chunk_drives:
        description: >
          Drives per job (results/population/{variant}/chunk{k}.npz): the unit of
          parallel and cluster work.  Bigger chunks vectorise better; a chunk holds its
          drives' noise, n_seeks (kf + 1) 8 bytes per drive (150 drives: 60 MB), at most
          4 GiB.
        type: integer
        minimum: 1
        default: 150
      tracks_per_surface:
        description: >
          Single-track seeks the STW makes per surface, for the time saved per surface
          (the paper: "over 500,000 single-track seeks per disk drive", Section III-A).
        type: integer
        minimum: 1
        default: 500000
      spread:
        description: >
          How the drives differ.  Relative standard deviations of normal draws,
          clipped at 3 sigma (no drive beyond), except ripple_amplitude (uniform).
        type: object
        additionalProperties: false
        default: {}
        properties:
          dominant_freq:
            description: >
              Natural frequency of the dominant closed-loop pole pair (eq. 10: 1286 Hz),
              relative std.  5 %: actuator inertia, torque constant and pivot stiffness
              vary by a few percent across a batch and move the closed loop's dominant
              pair with them.
            type: number
            minimum: 0
            maximum: 0.3
            default: 0.05
          dominant_damping:
            description: "Damping ratio of the dominant pair (eq. 10: 0.75), relative std."
            type: number
            minimum: 0
            maximum: 0.3
            default: 0.1
          mode_freq:
            description: >
              The structural mode's frequency (plant.mode_freq_hz and its antiresonance,
              scaled together), relative std.  2 % keeps the 6.8-6.9 kHz mode below the
              7.35 kHz Nyquist frequency at 3 sigma.
            type: number
            minimum: 0
            maximum: 0.3
            default: 0.02
          ripple_amplitude:
            description: >
              The encoder ripple's amplitude is uniform in
              plant.encoder_gain_variation (1 +- ripple_amplitude).
            type: number
            minimum: 0
            maximum: 1
            default: 0.5
          random_ripple_phase:
            description: >
              The ripple's phase is uniform in [0, 360) degrees per drive (where the
              grating's fringes start on each unit); false: every drive has
              plant.encoder_phase_deg.
            type: boolean
            default: true
          loop_gain:
            description: Loop gain (plant.loop_gain), relative std.
            type: number
            minimum: 0
            maximum: 0.3
            default: 0.05
  sensitivity:
    description: >
      Alternative settings, each run through the whole study (identification,
      fit, the four variants) with a few seeds, to show what each mechanism
      does to the paper's behaviours.  A scenario overrides keys of the plant
      and rls sections only.
    type: object
    additionalProperties: false
    default: {}
    properties:
      seeds:
        type: array
        items: {type: integer, minimum: 0}
        minItems: 1
        uniqueItems: true
        default: [101, 102]
        description: Noise seeds of each scenario's runs (each with its own identification and fit).
      scenarios:
        type: array
        default: []
        description: >
          The scenarios, each a name and the plant, identification, rls and
          prefilter keys it overrides; the table's first row is the config
          itself ("calibrated (config)"; "as configured" on the generic STW of
          plant.calibration).
        items:
          type: object
          additionalProperties: false
          required: [name]
          properties:
            name: {type: string, minLength: 1}
            plant:
              type: object
              propertyNames:
                enum: [normalise_dc, encoder_gain_offset, encoder_gain_variation, encoder_period,
                       encoder_phase_deg, loop_gain, sensor_noise,
                       quantisation, mode_freq_hz, mode_zero_freq_hz, mode_damping, pivot_freq_hz,
                       pivot_breakaway, pivot_damping, pivot_reference_rms, loop_gain_drift,
                       disturbance_rms, disturbance_freq_hz, disturbance_damping]
            rls:
              type: object
              propertyNames:
                enum: [p0, forgetting, form, regressor, encoder_offset_tracks, counts_per_track,
                       guard, guard_pole_radius, guard_zero_margin, guard_cancellation, leak,
                       leak_seeks, leak_start]
            identification:
              type: object
              propertyNames:
                enum: [rms, band_low_hz, band_high_hz, n_periods, period_samples, phases]
            prefilter:
              type: object
              propertyNames:
                enum: [order, corner_hz, initial_state]
  loop_suite:
    description: >
      Not in the paper: the study's seek runs on other closed loops (file), each with and
      without the paper drive's STW effects (its pivot friction and structural mode:
      plant.calibration paper against generic), each identified, fitted at its own orders
      and run as configured here (plant, identification, fit, seeks, rls, prefilter,
      covariance_reset, acceptance ...), on every seed.  The table is
      results/tables/loop_suite.csv; the start-up is sweeps.startup_seeks.
    type: object
    additionalProperties: false
    default: {}
    properties:
      file:
        type: string
        minLength: 1
        default: data/loop_suite.yaml
        description: >
          The suite: eq. (10) and loops built from physical parameters (actuator, modes,
          compensator, computation delay, sample time); each entry says why it is there.
      loops:
        type: array
        items: {type: string, minLength: 1}
        uniqueItems: true
        default: []
        description: The entries of the file run (their names); empty runs every entry.
      seeds:
        type: array
        items: {type: integer, minimum: 0}
        minItems: 1
        uniqueItems: true
        default: [2, 3, 4]
        description: Identification and seek-noise seeds of every loop's runs.
      stw_effects:
        type: array
        items: {type: boolean}
        minItems: 1
        uniqueItems: true
        default: [false, true]
        description: >
          Without (false) and with (true) the paper drive's pivot friction and structural
          mode (the mode steps aside on a loop whose Nyquist frequency it is not below).
      variants:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [nonadaptive, adaptive_baseline, adaptive_lpf, adaptive_lpf_reset, adaptive_safe]}
        default: [nonadaptive, adaptive_lpf, adaptive_lpf_reset, adaptive_safe]
        description: The variants run on every loop (nonadaptive is the reference of the check).
      corners:
        type: array
        minItems: 1
        uniqueItems: true
        items:
          anyOf:
            - {const: study}
            - {const: auto}
            - {type: number, exclusiveMinimum: 0}
        default: [study, auto]
        description: >
          The prefilter corners every loop runs with: study (the study's prefilter.corner_hz,
          the paper's 100 Hz), auto (prefilter.auto_fraction of each loop's own -3 dB
          bandwidth), or a corner in Hz.  The first is the suite's main setting (Tables
          L1-L3, Fig. S10, the check); the others are compared with it (Table L4).
      slack:
        type: number
        minimum: 0
        maximum: 10
        default: 0.2
        description: >
          The check of adaptive_safe (results/tables/loop_suite_check.csv): its steady-state
          mean t_s at most this many samples above the fixed inverse's, and no more
          censored seeks.
