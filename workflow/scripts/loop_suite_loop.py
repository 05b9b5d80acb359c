"""Rule loop_suite_loop: one loop of the suite built from its physical parameters."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import log_to
from adaptive_inverse.pipeline.loop_suite import SuiteLoop, build_loop, loop_structure
from adaptive_inverse.stw.loop import write_closed_loop

entry = snakemake.params.entry
name = snakemake.wildcards.suite_loop
with log_to(snakemake.log[0]) as log:
    loop = SuiteLoop(
        name=name,
        description=entry["description"],
        why="",
        expect=entry["expect"],
        build=entry["build"],
    )
    num, den, dt = build_loop(loop)
    got = loop_structure(num, den)
    if got != loop.expect:
        raise ValueError(
            f"loop suite {name}: built {got}, but the suite file expects {loop.expect} "
            "(change the entry's parameters or its expect)"
        )
    write_closed_loop(snakemake.output[0], num, den, dt, name=loop.description)
    log.info("%s: %s, T = %g s", name, got, dt)
