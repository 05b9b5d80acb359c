"""Layer 3, the simulated servo track writer: loops, the plant, identification, fits, seeks.

Builds on :mod:`adaptive_inverse.method`: a closed loop from a file becomes a synthetic drive
(:mod:`.plant`), which is identified (:mod:`.identification`), fitted (:mod:`.fitting`) and
run for consecutive seeks, one drive (:mod:`.seeks`) or many at once (:mod:`.batched`,
:mod:`.many`).

Modules
-------
loop            a closed loop from a file (``ClosedLoop``, the loop-file format)
hdd_loop        an HDD-like sampled-data loop built from physical parameters
model           the paper's model, eq. (10), as printed
plant           the synthetic STW: the truth loop with friction, noise and runout
identification  frequency-response identification at 100 tracks (Section III-A)
fitting         the weighted least-squares model fit (Section III-A)
seeks           consecutive single-track seek runs, nonadaptive and adaptive (III-B, IV, V)
run_config      a run from the config: its settings, variant and plant
run_files       a run's per-seek table and its ``.npz``
batched         the seek loop vectorised across drives, bit-identical to :mod:`.seeks`
many            a study's runs batched: grouped into :mod:`.batched` runs, the rest alone
"""
