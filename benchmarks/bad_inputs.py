"""How the pipeline meets bad input: many bad configs and files through ``snakemake -n``.

Run on demand (not a test), from the repository root::

    .venv/bin/python benchmarks/bad_inputs.py [--jobs 2]

Every case is a config that must not give a result (a non-finite or
out-of-range value of each numeric key, a wrong type, cross-key conflicts,
bad loop files, a bad sensitivity scenario; values valid key by key but
meaningless, loop files that are not loop files, a key given twice).  A
population damping spread that would reach critical damping is not among them:
the study caps it on every loop and says so in its scope notes.  Each is classified from the
dry run's exit code and output:

* ``refused``: non-zero exit, "invalid configuration" (or "invalid config file")
  and the key (or file) named, no Python traceback of ours;
* ``traceback``: non-zero exit without that;
* ``accepted``: exit 0 (a silent acceptance of a bad value).

The last line is ``bad_inputs TRIED REFUSED TRACEBACKS ACCEPTED``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import queue
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
from adaptive_inverse.config.defaults import schema_keys  # noqa: E402

COPY = ["Snakefile", "workflow", "config", "src", "data", "paper", ".test"]


def nest(path, value):
    out = value
    for key in reversed(path):
        out = {key: out}
    return out


def cases():
    """(label, config dict, text the message must contain, extra files)."""
    out = []
    for path, node in schema_keys():
        if node.get("type") not in ("number", "integer", ["number", "null"]):
            continue
        key = ".".join(path)
        values = [math.nan, math.inf, "twelve"]
        if "maximum" in node:
            values.append(node["maximum"] + 1)
        if "minimum" in node:
            values.append(node["minimum"] - 1)
        if "exclusiveMinimum" in node:
            values.append(node["exclusiveMinimum"])
        for v in values:
            out.append((f"{key} = {v!r}", nest(path, v), key, {}))
    cross = [
        (
            "reset seek beyond the run",
            {"covariance_reset": {"seek": 5000}},
            "covariance_reset.seek",
        ),
        ("d too long for kf", {"trajectory": {"d": 24}}, "seeks.kf"),
        (
            "example seek beyond the run",
            {"figures": {"example_seeks": [4000]}},
            "figures.example_seeks",
        ),
        (
            "ripple >= offset",
            {"plant": {"encoder_gain_offset": 0.3, "encoder_gain_variation": 0.4}},
            "plant.encoder_gain_variation",
        ),
        (
            "no FFT line in band",
            {"identification": {"band_low_hz": 7000.0, "band_high_hz": 7001.0}},
            "identification.band_low_hz",
        ),
        ("seek maps too large", {"seeks": {"kf": 10000}}, "GiB"),
        ("a 2/0 fit against kf", {"fit": {"n_poles": 2, "n_zeros": 2}}, "fit.n_zeros"),
        ("corner above Nyquist", {"prefilter": {"corner_hz": 9000.0}}, "prefilter.corner_hz"),
        (
            "variance-weighted fit without noise",
            {"plant": {"sensor_noise": 0.0}, "fit": {"method": "pooled"}},
            "plant.sensor_noise",
        ),
        (
            "bad scenario value",
            {"sensitivity": {"scenarios": [{"name": "x", "plant": {"sensor_noise": 5.0}}]}},
            "sensitivity.scenarios[0]",
        ),
        (
            "non-finite scenario value",
            {"sensitivity": {"scenarios": [{"name": "x", "rls": {"p0": math.nan}}]}},
            "sensitivity.scenarios.0.rls.p0",
        ),
        ("unknown key", {"plant": {"sensor_nosie": 0.01}}, "unknown key"),
        ("long-run block > run", {"longrun": {"block_seeks": 50000}}, "longrun.block_seeks"),
        (
            "population mode beyond Nyquist",
            {"population": {"spread": {"mode_freq": 0.1}}},
            "population.spread.mode_freq",
        ),
        (
            "population without the fixed inverse",
            {"population": {"variants": ["adaptive_lpf"]}},
            "population.variants",
        ),
        (
            "population chunk too large",
            {"population": {"chunk_drives": 20000}},
            "population.chunk_drives",
        ),
        (
            "population with the structural guard",
            {"rls": {"guard": "structural"}},
            "rls.guard",
        ),
        (
            "population ripple reaching the gain",
            {
                "plant": {"encoder_gain_variation": 0.5},
                "population": {"spread": {"ripple_amplitude": 1.0}},
            },
            "population.spread.ripple_amplitude",
        ),
    ]
    out += [(label, cfg, key, {}) for label, cfg, key in cross]
    out.append(
        (
            "unstable truth (pivot friction)",
            {"plant": {"pivot_freq_hz": 1000.0, "pivot_breakaway": 0.2, "pivot_damping": 0.05}},
            "plant.pivot_freq_hz",
            {},
        )
    )
    loops = {
        "unstable loop": {"num": [0.5], "den": [1.0, -1.5], "dt": 1e-4},
        "improper loop": {"num": [1.0, 0.5, 0.1], "den": [1.0, -0.5], "dt": 1e-4},
        "non-finite loop": '{"num": [NaN], "den": [1.0, -0.5], "dt": 1e-4}',
        "missing key loop": {"num": [1.0], "den": [1.0, -0.5]},
        "not JSON loop": "num = [1.0]",
        "DC gain 0.9 loop": {"num": [0.45], "den": [1.0, -0.5], "dt": 1e-4},
    }
    for label, data in loops.items():
        text = data if isinstance(data, str) else json.dumps(data)
        out.append(
            (
                label,
                {"plant": {"model_file": "loop.json"}, "fit": {"n_poles": 1, "n_zeros": 0}},
                "plant.model_file loop.json",
                {"loop.json": text},
            )
        )
    out.append(
        ("missing loop file", {"plant": {"model_file": "nowhere.json"}}, "plant.model_file", {})
    )
    out += hostile_cases()
    return out


def hostile_cases():
    """Values valid key by key but meaningless (tiny, huge, jointly impossible), loop files
    that are not loop files, and YAML that says one thing twice."""
    one = {"plant": {"model_file": "loop.json"}, "fit": {"n_poles": 1, "n_zeros": 0}}
    ok_loop = {"num": [0.5], "den": [1.0, -0.5], "dt": 1e-4}
    clustered = {
        "gain": 0.1**40,
        "numerator_factors": [[1.0]],
        "denominator_factors": [[1.0, -0.9]] * 40,
        "sample_time_s": 1e-4,
    }
    loops = {
        "UTF-16 loop file": json.dumps(ok_loop).encode("utf-16"),
        "loop file in both layouts": json.dumps({**ok_loop, "gain": 2.0}),
        "negative DC gain loop": json.dumps({**ok_loop, "num": [-0.5]}),
        "stated DC gain 1000x the coefficients'": json.dumps(
            {**ok_loop, "num": [0.0005], "stated": {"dc_gain": 1}}
        ),
        "41-pole loop": json.dumps({**ok_loop, "den": [1.0] + [0.0] * 41}),
        "40 poles at 0.9 (clustered)": json.dumps(clustered),
        "loop name of 121 characters": json.dumps({**ok_loop, "name": "x" * 121}),
        "loop file that is a FIFO": FIFO,
    }
    out = [
        (label, one, "plant.model_file loop.json", {"loop.json": text})
        for label, text in loops.items()
    ]
    configs = [
        ("forgetting 1e-300", {"rls": {"forgetting": 1e-300}}, "rls.forgetting"),
        ("forgetting 0.5 (memory 2 samples)", {"rls": {"forgetting": 0.5}}, "rls.forgetting"),
        (
            "pivot break-away 1e-300",
            {"plant": {"pivot_breakaway": 1e-300}},
            "plant.pivot_breakaway",
        ),
        ("structural mode at 1e-300 Hz", {"plant": {"mode_freq_hz": 1e-300}}, "plant.mode_freq_hz"),
        (
            "mode antiresonance at 1e-300 Hz",
            {"plant": {"mode_zero_freq_hz": 1e-300}},
            "plant.mode_zero_freq_hz",
        ),
        (
            "identification below one encoder step",
            {"identification": {"rms": 1e-300}},
            "identification.rms",
        ),
        (
            "auto corner of 1e-300 of the bandwidth",
            {"prefilter": {"corner_hz": "auto", "auto_fraction": 1e-300}},
            "prefilter.auto_fraction",
        ),
        ("corner 1e-6 Hz", {"prefilter": {"corner_hz": 1e-6}}, "prefilter.corner_hz"),
        ("band narrower than the noise", {"settling": {"window": 0.001}}, "settling.window"),
        ("leak that never starts", {"rls": {"leak": 0.1, "leak_start": 1000}}, "rls.leak_start"),
        (
            "long-run remedy that never starts",
            {"longrun": {"n_seeks": 400, "block_seeks": 100}},
            "rls.leak_start",
        ),
        (
            "sweep name with a newline",
            {
                "sweeps": {
                    "studies": [
                        {"name": "corner\n", "key": "prefilter.corner_hz", "values": [50.0]}
                    ]
                }
            },
            "sweeps.studies",
        ),
        (
            "sweep value 1e300 (its label names a file)",
            {"sweeps": {"studies": [{"name": "w", "key": "settling.window", "values": [1e300]}]}},
            "sweeps.studies",
        ),
        (
            "two scenarios with one name",
            {
                "sensitivity": {
                    "scenarios": [
                        {"name": "x", "plant": {"sensor_noise": 0.005}},
                        {"name": "x", "plant": {"sensor_noise": 0.01}},
                    ]
                }
            },
            "sensitivity.scenarios",
        ),
        ("population of one drive", {"population": {"n_drives": 1}}, "population.n_drives"),
    ]
    out += [(label, cfg, key, {}) for label, cfg, key in configs]
    # YAML that gives a key twice: plain YAML keeps the last silently
    out.append(("a key given twice", "seeks:\n  n_seeks: 500\n  n_seeks: 1000\n", "n_seeks", {}))
    return out


#: A loop "file" that is a named pipe (a read would block forever).
FIFO = object()


def run_case(work: Path, case) -> str:
    label, cfg, key, files = case
    with tempfile.TemporaryDirectory(dir=work) as tmp:
        for name, text in files.items():
            target = work / name
            target.unlink(missing_ok=True)
            if text is FIFO:
                os.mkfifo(target)
            elif isinstance(text, bytes):
                target.write_bytes(text)
            else:
                target.write_text(text)
        cfg_file = Path(tmp) / "bad.yaml"
        # .nan and .inf for non-finite floats; a string is the YAML itself
        cfg_file.write_text(cfg if isinstance(cfg, str) else yaml.safe_dump(cfg))
        env = dict(os.environ, PYTHONPATH=str(work / "src"))
        proc = subprocess.run(  # a hang (a FIFO read) counts as a traceback after 60 s
            [
                sys.executable,
                "-m",
                "snakemake",
                "-n",
                "--cores",
                "1",
                "--configfile",
                str(cfg_file),
            ],
            cwd=work,
            env=env,
            capture_output=True,
            text=True,
            timeout=60,
        )
    out = proc.stdout + proc.stderr
    if proc.returncode == 0:
        return "accepted"
    if ("invalid configuration" in out or "invalid config file" in out) and key in out:
        return "refused"
    return "traceback"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args(argv)
    all_cases = cases()
    with tempfile.TemporaryDirectory(prefix="bad_inputs_") as tmp:
        works = []
        for j in range(args.jobs):
            w = Path(tmp) / f"w{j}"
            w.mkdir()
            for name in COPY:
                src = ROOT / name
                (
                    shutil.copytree(src, w / name, symlinks=True)
                    if src.is_dir()
                    else shutil.copy2(src, w / name)
                )
            works.append(w)
        free = queue.Queue()
        for w in works:
            free.put(w)

        seconds = {}

        def one(case):
            w = free.get()  # a work tree of its own for each running case
            t0 = time.perf_counter()
            try:
                return run_case(w, case)
            finally:
                seconds[case[0]] = time.perf_counter() - t0
                free.put(w)

        with ThreadPoolExecutor(args.jobs) as pool:
            verdicts = list(pool.map(one, all_cases))
    counts = {v: verdicts.count(v) for v in ("refused", "traceback", "accepted")}
    for (label, *_), verdict in zip(all_cases, verdicts, strict=True):
        if verdict != "refused":
            print(f"{verdict:9s} {label}")
    slowest = max(seconds, key=seconds.get)
    print(f"slowest case {seconds[slowest]:.1f} s ({slowest}), {args.jobs} at a time")
    print(
        f"{len(all_cases)} bad inputs: {counts['refused']} refused with the key named, "
        f"{counts['traceback']} tracebacks, {counts['accepted']} accepted"
    )
    print(
        f"bad_inputs {len(all_cases)} {counts['refused']} {counts['traceback']} "
        f"{counts['accepted']}"
    )


if __name__ == "__main__":
    main()
