"""cocotb testbench of agr's AXI4-Stream wrappers (`--interface axis`) of the 3D CORDIC (both
architectures) and of the vector interpolator, checked against the Python golden model of the
package's own configuration.

The streams' packing comes from params.json (`interface`: every field's lsb, bits and
signedness, and the CORDIC wrapper's stream options). The input stream's TVALID rises at random
and then stays high with the same TDATA until the handshake, as AXI4-Stream requires of a
master; the output stream's TREADY is random every clock (a non-blocking wrapper has none: every
beat is taken), and so is aclken where the wrapper has it (a beat transfers only on an edge with
it high). Every output beat must be the next result in order (for the interpolator,
m_axis_tlast exactly on each span's last vector; for the CORDIC, m_axis_tuser its err and user
bits and m_axis_tlast the TLAST it came in with), exactly one per input (per step), and the
wrapper must hold a waiting beat (TVALID high, TDATA, TUSER and TLAST unchanged) until its
handshake."""

import cocotb
import numpy as np
from cocotb.clock import Clock

import agr_golden
from agr_golden.testbench import check, count, field_bits, package, params, rng, stream, unpack


def cordic_beats(p, r, n):
    """(tdata values, tuser, tlast) per input beat; per output beat (x, y, z) and the side
    ports' values (m_axis_tuser: err and the user bits above it; m_axis_tlast); the side ports'
    names."""
    layout = p["interface"]
    core = agr_golden.Cordic.from_package(package())
    vec = [(t, ph, i) for _, t, ph, i in core.hard_cases()]
    half = 1 << (core.angle_bits - 1)
    vec += [(r.randrange(-half, half), r.randint(-core.phi_max, core.phi_max), r.randint(core.rom_iterations, core.iterations)) for _ in range(n)]
    out = core.eval_batch(np.array([v[0] for v in vec], dtype=np.int64), np.array([v[1] for v in vec], dtype=np.int64), np.array([v[2] for v in vec], dtype=np.int64))
    ib, ub = field_bits(layout, "s_axis_tuser", "iters"), field_bits(layout, "s_axis_tuser", "user")
    e = field_bits(layout, "m_axis_tuser", "err")
    tlast = "s_axis_tlast" in layout
    sides = (["m_axis_tuser"] if "m_axis_tuser" in layout else []) + (["m_axis_tlast"] if tlast else [])
    beats, want = [], []
    for (t, ph, i), row in zip(vec, out):
        user = r.getrandbits(ub) if ub else 0
        last = r.random() < 0.25 if tlast else None
        beats.append(((t, ph), i | user << ib, last))
        side = []
        if "m_axis_tuser" in layout:
            side.append((int(core.err(t, ph)) if e else 0) | user << e)
        if tlast:
            side.append(int(last))
        want.append((tuple(int(c) for c in row), tuple(side)))
    return beats, want, sides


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
            want.append((tuple(int(c) for c in row), (int(k == len(rows) - 1),)))
    return beats, want, ["m_axis_tlast"]


@cocotb.test()
async def axis_wrapper_matches_golden_model(dut):
    p = params()
    layout = p["interface"]
    assert layout["kind"] == "axis", "run.py gives this testbench AXI4-Stream packages"
    r = rng()
    if p["core"] == "cordic":
        beats, want, sides = cordic_beats(p, r, count(600))
    else:
        beats, want, sides = vinterp_beats(p, r, count(40))
    cocotb.log.info("%s: %d input beats, %d output beats expected; side ports %s", p["name"], len(beats), len(want), sides or "none")

    Clock(dut.aclk, 10, unit="ns").start()
    out = await stream(dut, r, layout, beats, len(want), sides, reset_cycles=3)
    got = [(unpack(layout["m_axis_tdata"], d), side) for d, side in out]
    check("output beat", got, want, lambda k: f"beat {k}, side ports {sides} = {want[k][1]}")
