"""Layer 2, the paper's method: trajectory, inversion, RLS and what checks them.

Pure numerical functions and small stateful objects (an estimator, a prefilter) that know
nothing of drives, files or studies; they import only :mod:`adaptive_inverse.errors` and
each other.

Modules
-------
polynomials   coefficient arrays: products, ``theta`` <-> ``(B, A)``, DC gain, response, bandwidth
trajectory    the desired output, eq. (1)
filtering     eq. (1)'s command increments and the inverse's per-seek response
settling      settling time (Section I) and periodicity measures
inversion     the stable approximate NMP inverse, eq. (2)-(9)
nmp_inverses  the alternatives to the Taylor inverse (ZPETC, ZMETC, ...) in one interface
rls           recursive least squares, eq. (11)-(16), in its numerical forms
estimators    what supplies each seek's model (fixed, RLS forms) behind one interface
fixed_point   a DSP's fixed-point words, simulated exactly, and the RLS in them
prefilter     the RLS prefilters of Fig. 6 (Section V-B)
guards        checks of a new estimate before it is inverted
structure     the structure monitor: each seek's inverse against the identified structure
acceptance    safe acceptance of the adaptive inverse (variant ``adaptive_safe``)
online_d      the trajectory's ``d`` chosen on-line from the estimate
"""
