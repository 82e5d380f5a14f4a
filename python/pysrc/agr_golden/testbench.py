"""cocotb helpers for agr's generated packages, installed with the golden models: the package
under test and its params.json, the run's size and seed (from `python/cocotb_tb/run.py`, through
the environment), port packing (`bits`, `drive`; the AXI4-Stream fields of params.json's
`interface` with `pack`, `unpack`, `field_bits`), a driver and monitor of a wrapper's two
streams with its AXI4-Stream rules (`stream`: random TVALID held until the handshake, random
TREADY and aclken, the held-beat check), and the scoreboard (`check`: the RTL's results against
the golden model's, in order, naming the first difference).

    from agr_golden.testbench import check, package, params, stream

It needs cocotb (`import agr_golden` alone does not)."""

import json
import os
import random
from pathlib import Path

import cocotb
from cocotb.triggers import RisingEdge

__all__ = ["package", "params", "count", "rng", "bits", "drive", "xyz", "check", "reset", "settle_cycles", "pack", "unpack", "field_bits", "stream"]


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


def pack(fields, values) -> int:
    """Fields (params.json's list) and their values as one TDATA word: each field at its lsb,
    sign- or zero-extended to the next field."""
    word = 0
    for f, v in zip(fields, values):
        width = (f["bits"] + 7) // 8 * 8
        word |= bits(v, width) << f["lsb"]
    return word


def unpack(fields, word: int) -> tuple:
    """A stream word as its fields' values (params.json's list), each signed field
    sign-extended from its bits: what `pack` put there."""
    out = []
    for f in fields:
        v = (word >> f["lsb"]) & ((1 << f["bits"]) - 1)
        if f["signed"] and v >> (f["bits"] - 1):
            v -= 1 << f["bits"]
        out.append(v)
    return tuple(out)


def field_bits(layout, stream: str, name: str) -> int:
    """Bits of the field `name` of a stream in params.json's layout (0 when it has none)."""
    return sum(f["bits"] for f in layout.get(stream, []) if f["name"] == name)


async def stream(dut, r, layout, beats, n_out: int, side, reset_cycles: int, idle_cycles: int = 40):
    """Drive `beats` ((tdata values, tuser) or (tdata values, tuser, tlast) each) into the slave
    stream and take the master stream's beats, on aclk (already running), after holding
    aresetn low `reset_cycles` clocks: TVALID rises at random and holds its beat until the
    handshake, TREADY (where the wrapper has it) and aclken (where it has it) are random every
    clock. Returns (TDATA, the side ports' values) per output beat: `side` names one port (its
    value), a list of them (a tuple of their values), or None. It returns once every input is
    in and `n_out` beats are out and nothing more came for `idle_cycles` clocks; fails when the
    wrapper drops TVALID or changes a waiting beat before its handshake."""
    names = [side] if isinstance(side, str) else list(side or [])
    s_ready_port = layout.get("s_axis_tready", True) is not False
    m_ready_port = layout.get("m_axis_tready", True) is not False
    ken_port = layout.get("aclken") is True
    has_tuser = layout.get("s_axis_tuser_bits", 0) > 0
    dut.s_axis_tvalid.value = 0
    if m_ready_port:
        dut.m_axis_tready.value = 0
    if ken_port:
        dut.aclken.value = 1
    dut.aresetn.value = 0
    for _ in range(reset_cycles):
        await RisingEdge(dut.aclk)
    dut.aresetn.value = 1

    def sides():
        values = tuple(int(getattr(dut, n).value) for n in names)
        return values[0] if isinstance(side, str) else values

    got = []
    sent = 0
    s_valid = False
    m_ready = not m_ready_port
    ken = True
    waiting = None
    idle = 0
    for cycle in range(80 * (n_out + 100)):
        await RisingEdge(dut.aclk)
        # The handshakes of this edge, from the values before it (none with aclken low).
        if ken and s_valid and (not s_ready_port or int(dut.s_axis_tready.value)):
            sent += 1
            s_valid = False
        m_valid = int(dut.m_axis_tvalid.value)
        beat = (int(dut.m_axis_tdata.value), sides()) if m_valid else None
        if waiting is not None:
            assert m_valid and beat == waiting, f"output {len(got)}: the wrapper dropped TVALID or changed TDATA/{names} before the handshake ({waiting} then {beat})"
        if m_valid and m_ready and ken:
            got.append(beat)
            waiting = None
        else:
            waiting = beat
        # The next inputs: a new beat at random once the last one is taken; a random ready and
        # aclken.
        if not s_valid and sent < len(beats) and r.random() < 0.8:
            values, user, *last = beats[sent]
            dut.s_axis_tdata.value = pack(layout["s_axis_tdata"], values)
            if has_tuser:
                dut.s_axis_tuser.value = user
            if last and last[0] is not None:
                dut.s_axis_tlast.value = int(last[0])
            s_valid = True
        dut.s_axis_tvalid.value = int(s_valid)
        if m_ready_port:
            m_ready = r.random() < 0.7
            dut.m_axis_tready.value = int(m_ready)
        if ken_port:
            ken = r.random() < 0.85
            dut.aclken.value = int(ken)
        if sent == len(beats) and len(got) >= n_out:
            idle += 1
            if idle > idle_cycles:
                break
    return got
