"""Layer 4, the studies: what the runs of :mod:`adaptive_inverse.stw` are turned into.

Each module takes runs (or runs them) and returns tables as data; none draws.

Modules
-------
tables      the paper's summary tables (Tables I-III), from the runs
fidelity    how closely the reproduction tells the paper's story, long runs, NMP tracking
mechanism   why the fixed inverse degrades (the pivot friction's two loops)
sweeps      one config key over a list of values, several noise seeds each
population  a population of drives, each its own loop, the seek study on all
dsp         the adaptive inverse on a drive's DSP: cycles, words, precision
"""
