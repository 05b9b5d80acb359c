"""Layer 6, the pipeline: checks before work, the study as a whole, its report and paper.

Modules
-------
validation  configuration and loop-file checks, naming the key and what is allowed
scope       which studies apply to a loop, and why the others step aside
study       one study outside Snakemake (identify -> fit -> seeks), the Python API
models      the identification and fit steps as the rules run them (files in, files out)
loop_suite  the study's seek runs on loops other than the one it was tuned on
claims      every sentence of the paper that states a result, as a check
report      the Snakemake report's table pages
paper       the paper's build (jupytext -> typst -> PDF)
warm        the warm worker: a local run's jobs forked from one process that has imported
            what they import
cli         the command line
"""
