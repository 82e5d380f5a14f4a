"""What the cocotb testbenches share: the package under test and its params.json, the run's
size and seed (from run.py, through the environment), and port packing helpers."""

import json
import os
import random
from pathlib import Path

import cocotb
from cocotb.triggers import RisingEdge


def package() -> Path:
    """The generated package under test (AGR_PACKAGE)."""
    return Path(os.environ["AGR_PACKAGE"])


def params() -> dict:
    """The package's params.json."""
    return json.loads((package() / "params.json").read_text())


def count(default: int) -> int:
    """Random vectors (or spans, or beats) to drive on top of the named hard cases."""
    return int(os.environ.get("AGR_VECTORS", default))


def rng() -> random.Random:
    """The run's random source (AGR_SEED), logged so that a failure can be repeated."""
    seed = int(os.environ.get("AGR_SEED", "1"))
    cocotb.log.info("seed %d (run.py --seed %d repeats this run)", seed, seed)
    return random.Random(seed)


def bits(value: int, width: int) -> int:
    """A signed or unsigned integer as the width-bit pattern a port takes."""
    return value & ((1 << width) - 1)


def drive(dut, **ports) -> None:
    """Set each named input port to a value, given as (value, width): the value as the
    width-bit pattern the port takes."""
    for name, (value, width) in ports.items():
        getattr(dut, name).value = bits(value, width)


def xyz(dut) -> tuple:
    """The unit vector at a rotation core's outputs, as signed integers (x, y, z)."""
    return (dut.x.value.to_signed(), dut.y.value.to_signed(), dut.z.value.to_signed())


def check(name: str, got: list, want: list, describe) -> None:
    """Fail naming the first difference (describe(k) says what item k was), or a count that
    differs."""
    for k, (g, w) in enumerate(zip(got, want)):
        assert g == w, f"{name} {k} ({describe(k)}): RTL {g}, golden model {w}"
    assert len(got) == len(want), f"{name}: the RTL gave {len(got)} results for {len(want)} inputs"
    cocotb.log.info("%s: %d results, all equal to the golden model", name, len(got))


async def reset(dut, clk, cycles: int = 3) -> None:
    """Synchronous reset for a few clocks (the inputs that enable things held low)."""
    dut.rst.value = 1
    for _ in range(cycles):
        await RisingEdge(clk)
    dut.rst.value = 0


def settle_cycles(p: dict, core) -> int:
    """Enabled cycles from an input to its result: params.json's latency, a number for the
    pipelined cores, a formula in iters for the iterative ones (bounded by N + 2)."""
    lat = p["latency"]
    return lat if isinstance(lat, int) else core.iterations + 2
