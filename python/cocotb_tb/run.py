#!/usr/bin/env python3
"""Run the cocotb testbench of a generated agr package on Icarus Verilog.

    python3 python/cocotb_tb/run.py PACKAGE_DIR [--vectors N] [--seed S] [--build-dir DIR] [--waves]

The package's params.json says which core it is (cordic, vinterp, texture) and so which
testbench of this folder runs (test_<core>.py, or for a core behind its AXI4-Stream wrapper
test_axis.py, CORDIC or interpolator, or test_axis_texture.py); its .f file lists the Verilog
sources. The
testbench checks the RTL against the agr_golden module (pip install ./python) built from the
same params.json. Exits 0 when every cocotb test passed, 1 otherwise (2 for bad arguments)."""

import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
TESTBENCHES = {"cordic": "test_cordic", "vinterp": "test_vinterp", "texture": "test_texture"}
# The testbenches of the cores behind their AXI4-Stream wrappers (`--interface axis`).
AXIS = {"cordic": "test_axis", "vinterp": "test_axis", "texture": "test_axis_texture"}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("package", type=Path, help="a folder agr generate wrote (params.json, .f, .v)")
    ap.add_argument("--vectors", type=int, help="random vectors, spans or beats on top of the hard cases (each testbench has its default)")
    ap.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    ap.add_argument("--build-dir", type=Path, help="where Icarus builds and the results go (default: sim_build/NAME)")
    ap.add_argument("--waves", action="store_true", help="record an FST waveform in the build folder")
    a = ap.parse_args()

    pkg = a.package.resolve()
    pj = pkg / "params.json"
    try:
        params = json.loads(pj.read_text())
    except OSError as e:
        print(f"run.py: {pj}: {e.strerror}", file=sys.stderr)
        return 2
    except json.JSONDecodeError as e:
        print(f"run.py: {pj}:{e.lineno}: {e.msg}", file=sys.stderr)
        return 2
    core, top = params.get("core"), params.get("top")
    axis = params.get("interface", {}).get("kind") == "axis"
    if core not in TESTBENCHES or (axis and core not in AXIS):
        kind = f"`{core}` core behind AXI4-Stream" if axis else f"`{core}` core"
        print(f"run.py: {pj}: a {kind} has no cocotb testbench (there are: {', '.join(TESTBENCHES)}, and {', '.join(AXIS)} behind AXI4-Stream)", file=sys.stderr)
        return 2
    module = AXIS[core] if axis else TESTBENCHES[core]
    flist = pkg / f"{params['name']}.f"
    try:
        sources = [pkg / line.strip() for line in flist.read_text().splitlines() if line.strip() and not line.startswith("//")]
    except OSError as e:
        print(f"run.py: {flist}: {e.strerror}", file=sys.stderr)
        return 2

    from cocotb_tools.check_results import get_results
    from cocotb_tools.runner import get_runner

    build = (a.build_dir or Path("sim_build") / params["name"]).resolve()
    runner = get_runner("icarus")
    runner.build(sources=sources, hdl_toplevel=top, build_dir=build, timescale=("1ns", "1ps"), waves=a.waves, always=True)
    # Nothing written beside the testbenches: bytecode off, the results in the build folder.
    env = {"AGR_PACKAGE": str(pkg), "AGR_SEED": str(a.seed), "PYTHONDONTWRITEBYTECODE": "1"}
    if a.vectors is not None:
        env["AGR_VECTORS"] = str(a.vectors)
    results = runner.test(hdl_toplevel=top, test_module=module, test_dir=HERE, build_dir=build, extra_env=env, waves=a.waves, results_xml=str(build / "results.xml"))
    tests, failed = get_results(Path(results))
    print(f"run.py: {params['name']}: {tests} cocotb test(s), {failed} failed (results: {results})")
    return 0 if tests > 0 and failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
