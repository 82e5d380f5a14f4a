"""cocotb testbench of agr's AXI4-Stream wrappers (`--interface axis`) of the 3D CORDIC (both
architectures) and of the vector interpolator, checked against the Python golden model of the
package's own configuration.

The streams' packing comes from params.json (`interface`: every field's lsb, bits and
signedness). The input stream's TVALID rises at random and then stays high with the same
TDATA until the handshake, as AXI4-Stream requires of a master; the output stream's TREADY is
random every clock. Every output beat must be the next result in order (for the interpolator,
m_axis_tlast exactly on each span's last vector), exactly one per input (per step), and the
wrapper must hold a waiting beat (TVALID high, TDATA and TLAST unchanged) until its
handshake."""

import cocotb
import numpy as np
from cocotb.clock import Clock
from cocotb.triggers import RisingEdge

import agr_golden
from agr_tb import bits, check, count, package, params, rng


def pack(fields, values) -> int:
    """Fields (params.json's list) and their values as one TDATA word: each field at its lsb,
    sign- or zero-extended to the next field."""
    word = 0
    for f, v in zip(fields, values):
        width = (f["bits"] + 7) // 8 * 8
        word |= bits(v, width) << f["lsb"]
    return word


def unpack(fields, word: int):
    out = []
    for f in fields:
        v = (word >> f["lsb"]) & ((1 << f["bits"]) - 1)
        if f["signed"] and v >> (f["bits"] - 1):
            v -= 1 << f["bits"]
        out.append(v)
    return tuple(out)


def cordic_beats(p, r, n):
    """(tdata values, tuser, expected) per input beat, and the expected outputs."""
    core = agr_golden.Cordic.from_package(package())
    vec = [(t, ph, i) for _, t, ph, i in core.hard_cases()]
    half = 1 << (core.angle_bits - 1)
    vec += [(r.randrange(-half, half), r.randint(-core.phi_max, core.phi_max), r.randint(core.rom_iterations, core.iterations)) for _ in range(n)]
    out = core.eval_batch(np.array([v[0] for v in vec], dtype=np.int64), np.array([v[1] for v in vec], dtype=np.int64), np.array([v[2] for v in vec], dtype=np.int64))
    beats = [((t, ph), i) for t, ph, i in vec]
    want = [(tuple(int(c) for c in row), None) for row in out]
    return beats, want


def vinterp_beats(p, r, n):
    it = agr_golden.Interp.from_package(package())
    modes = it.cordic.modes
    pairs = [((1, 0, 0), (0, 1, 0), 1), ((0.6, 0, 0.8), (0.6, 0, 0.8), 5), ((1, 0, 0), (-1, 0, 0), 9), ((0, 0, 1), (0.5, -0.5, 0.2), 3), ((0.2, 0.3, 0.9), (-0.7, 0.1, -0.2), it.max_steps)]
    for _ in range(n):
        a = tuple(r.uniform(-1, 1) for _ in range(3))
        b = tuple(r.uniform(-1, 1) for _ in range(3))
        if sum(c * c for c in a) > 1e-3 and sum(c * c for c in b) > 1e-3:
            pairs.append((a, b, r.randint(1, min(it.max_steps, 24))))
    beats, want = [], []
    for a, b, steps in pairs:
        span = it.setup(it.to_polar(a), it.to_polar(b), steps)
        iters = r.choice(modes)
        beats.append((span, iters))
        rows = it.span(span, iters)
        for k, row in enumerate(rows):
            want.append((tuple(int(c) for c in row), k == len(rows) - 1))
    return beats, want


@cocotb.test()
async def axis_wrapper_matches_golden_model(dut):
    p = params()
    layout = p["interface"]
    assert layout["kind"] == "axis", "run.py gives this testbench AXI4-Stream packages"
    r = rng()
    if p["core"] == "cordic":
        beats, want = cordic_beats(p, r, count(600))
    else:
        beats, want = vinterp_beats(p, r, count(40))
    has_last = "m_axis_tlast" in layout
    cocotb.log.info("%s: %d input beats, %d output beats expected", p["name"], len(beats), len(want))

    Clock(dut.aclk, 10, unit="ns").start()
    side = "m_axis_tlast" if has_last else None
    out = await stream(dut, r, layout, beats, len(want), side, reset_cycles=3)
    got = [(unpack(layout["m_axis_tdata"], d), bool(x) if has_last else None) for d, x in out]
    check("output beat", got, want, lambda k: "span's last" if want[k][1] else f"beat {k}")


async def stream(dut, r, layout, beats, n_out: int, side, reset_cycles: int, idle_cycles: int = 40):
    """Drive `beats` ((tdata values, tuser) each) into the slave stream and take the master
    stream's beats, on aclk (already running), after holding aresetn low `reset_cycles`
    clocks: TVALID rises at random and holds its beat until the handshake, TREADY is random
    every clock. Returns (TDATA, the `side` port's value or None) per output beat, once every
    input is in and `n_out` beats are out and nothing more came for `idle_cycles` clocks;
    fails when the wrapper drops TVALID or changes a waiting beat before its handshake."""
    dut.s_axis_tvalid.value = 0
    dut.m_axis_tready.value = 0
    dut.aresetn.value = 0
    for _ in range(reset_cycles):
        await RisingEdge(dut.aclk)
    dut.aresetn.value = 1

    got = []
    sent = 0
    s_valid = False
    m_ready = False
    waiting = None
    idle = 0
    for cycle in range(80 * (n_out + 100)):
        await RisingEdge(dut.aclk)
        # The handshakes of this edge, from the values before it.
        if s_valid and int(dut.s_axis_tready.value):
            sent += 1
            s_valid = False
        m_valid = int(dut.m_axis_tvalid.value)
        beat = (int(dut.m_axis_tdata.value), int(getattr(dut, side).value) if side else None) if m_valid else None
        if waiting is not None:
            assert m_valid and beat == waiting, f"output {len(got)}: the wrapper dropped TVALID or changed TDATA/{side} before the handshake ({waiting} then {beat})"
        if m_valid and m_ready:
            got.append(beat)
            waiting = None
        else:
            waiting = beat
        # The next inputs: a new beat at random once the last one is taken; a random ready.
        if not s_valid and sent < len(beats) and r.random() < 0.8:
            values, user = beats[sent]
            dut.s_axis_tdata.value = pack(layout["s_axis_tdata"], values)
            dut.s_axis_tuser.value = user
            s_valid = True
        dut.s_axis_tvalid.value = int(s_valid)
        m_ready = r.random() < 0.7
        dut.m_axis_tready.value = int(m_ready)
        if sent == len(beats) and len(got) >= n_out:
            idle += 1
            if idle > idle_cycles:
                break
    return got
