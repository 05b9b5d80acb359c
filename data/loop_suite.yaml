# The loop suite: closed loops the study runs on besides the one it was calibrated on.
#
# Each loop but eq. (10) is built, not fitted: a continuous actuator (a rigid-body double
# integrator K/s^2, structural modes in modal form with their residues relative to the rigid
# body, a first-order power-amplifier/coil pole), a lead compensator (zero at w_c/lead_ratio,
# pole at lead_ratio*w_c, optionally an integrator with its zero at w_c/integrator_ratio),
# both discretised with ZOH, a computation delay of delay_samples samples, the gain set for
# the crossover, unity feedback (adaptive_inverse.pipeline.loop_suite.build_loop, as
# adaptive_inverse.stw.hdd_loop).  The orders, relative degree and NMP zeros follow from the
# physics; "expect" records them and the test checks the built loop against it.
#
# A user's loop joins the suite as an entry with model_file (like eq. 10's).
loops:
  - name: paper_eq10
    description: "eq. (10): the paper's STW loop (68 us)"
    model_file: data/paper_model.json
    why: >
      The loop the study is calibrated on, as the paper prints it: its two NMP zeros and
      relative degree 2 are the paper's Section III-A model.
    expect: {poles: 7, zeros: 5, relative_degree: 2, nmp_zeros: 2}
  - name: hdd_37us
    description: "HDD-like loop: two modes, integrator plus lead (37.9 us)"
    dt: 37.9e-6
    crossover_hz: 600.0
    modes: [[4200.0, 0.02, 0.35], [7800.0, 0.015, -0.25]]
    amplifier_hz: 9000.0
    integrator_ratio: 10.0
    lead_ratio: 4.0
    delay_samples: 0
    why: >
      The README's example (python -m adaptive_inverse.stw.hdd_loop): a drive's track-following
      loop, whose integrator makes a slow pole-zero dipole near z = 1.
    expect: {poles: 9, zeros: 8, relative_degree: 1, nmp_zeros: 1}
  - name: rigid_100us
    description: "rigid body, amplifier, lead, one-sample computation delay (100 us)"
    dt: 100.0e-6
    crossover_hz: 300.0
    modes: []
    amplifier_hz: 3000.0
    integrator_ratio: null
    lead_ratio: 3.0
    delay_samples: 1
    why: >
      A slow sampler (10 kHz) with the computation delay of a controller that outputs at
      the next sample: relative degree 2; the ZOH sampling zero of the third-order actuator
      (near -2.5) is the one NMP zero.
    expect: {poles: 5, zeros: 3, relative_degree: 2, nmp_zeros: 1}
  - name: lead_40us
    description: "rigid body, amplifier, lead only (40 us)"
    dt: 40.0e-6
    crossover_hz: 800.0
    modes: []
    amplifier_hz: 6000.0
    integrator_ratio: null
    lead_ratio: 4.0
    delay_samples: 0
    why: >
      The smallest loop a voice-coil actuator gives: fourth order, relative degree 1, one
      NMP sampling zero.
    expect: {poles: 4, zeros: 3, relative_degree: 1, nmp_zeros: 1}
  - name: dipole_68us
    description: "slow integrator dipole, one mode (68 us)"
    dt: 68.0e-6
    crossover_hz: 300.0
    modes: [[5000.0, 0.02, 0.3]]
    amplifier_hz: 9000.0
    integrator_ratio: 20.0
    lead_ratio: 3.0
    delay_samples: 0
    why: >
      The paper's sample time, with a slow integrator (zero at w_c/20): the closed loop has
      a pole-zero dipole at z of about 0.993, whose time constant is longer than a seek and
      which the seeks barely excite.
    expect: {poles: 7, zeros: 6, relative_degree: 1, nmp_zeros: 1}
  - name: noncollocated_50us
    description: "non-collocated mode, two-sample delay (50 us)"
    dt: 50.0e-6
    crossover_hz: 400.0
    modes: [[2000.0, 0.03, -1.3], [4500.0, 0.02, 0.4]]
    amplifier_hz: null
    integrator_ratio: null
    lead_ratio: 3.0
    delay_samples: 2
    why: >
      A mode whose residue is larger than the rigid body's and of the opposite sign (sensor
      and actuator on either side of a flexible arm) puts a zero pair in the right half
      plane; with two samples of delay, relative degree 3 and three NMP zeros, one of them
      close to the unit circle (near -1.03).  Its fit converges slowly (about 280 SK
      iterations to the default tolerance), so the entry raises fit.max_iterations.
    fit: {max_iterations: 1000}
    expect: {poles: 9, zeros: 6, relative_degree: 3, nmp_zeros: 3}
  - name: mode_20us
    description: "non-collocated mode, amplifier, two-sample delay (20 us)"
    dt: 20.0e-6
    crossover_hz: 900.0
    modes: [[5000.0, 0.02, -1.3]]
    amplifier_hz: 12000.0
    integrator_ratio: null
    lead_ratio: 4.0
    delay_samples: 2
    why: >
      A fast sampler (50 kHz): the seek's 49 samples span only about 1 ms, and every pole
      of the loop sits close to z = 1.  Relative degree 3, two NMP zeros (the mode's and
      the sampling zero).  Its fit converges slowly (fit.max_iterations raised).
    fit: {max_iterations: 1000}
    expect: {poles: 8, zeros: 5, relative_degree: 3, nmp_zeros: 2}
  - name: dual_mode_20us
    description: "two modes, one non-collocated, two-sample delay (20 us)"
    dt: 20.0e-6
    crossover_hz: 900.0
    modes: [[5000.0, 0.02, -1.3], [11000.0, 0.015, 0.2]]
    amplifier_hz: 15000.0
    integrator_ratio: null
    lead_ratio: 4.0
    delay_samples: 2
    why: >
      The largest loop of the suite (10 poles): a second, collocated mode at 11 kHz on the
      fast sampler.  Its polynomial fit is the hardest of the suite: on some identification
      seeds it finds NMP zeros the loop does not have.  (With an integrator as well, the
      11-pole loop's fit diverges on some seeds: its poles crowd z = 1.)
    fit: {max_iterations: 1000}
    expect: {poles: 10, zeros: 7, relative_degree: 3, nmp_zeros: 2}
