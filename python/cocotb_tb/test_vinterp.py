"""cocotb testbench of a generated vector-interpolator package, checked against the Python
golden model agr_golden.Interp of the package's own configuration.

Spans go from one normal to another (to_polar and setup of the golden model make the start
ports): named hard cases (identical and antipodal endpoints, a pole at either end, the azimuth
wrap at +-pi, one step, the longest span) and seeded random ones, each at a random iteration
count of the core's modes, started back to back while the clock enable drops at random. The
vectors must come out in order, span after span, equal to Interp.span."""

import math

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, ReadOnly, RisingEdge

import agr_golden
from agr_golden.testbench import check, count, drive, package, params, reset, rng, settle_cycles, xyz


def normal(r):
    """A random unit normal."""
    while True:
        v = [r.gauss(0, 1) for _ in range(3)]
        n = math.sqrt(sum(c * c for c in v))
        if n > 1e-3:
            return tuple(c / n for c in v)


def spans_of(it: agr_golden.Interp, r, n: int):
    """(name, span, iters) of the hard cases, then n random spans."""
    modes = it.cordic.modes
    pick = lambda: r.choice(modes)
    named = [
        ("identical endpoints", (0.6, 0.0, 0.8), (0.6, 0.0, 0.8), 17),
        ("antipodal endpoints", (1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), 33),
        ("from the north pole", (0.0, 0.0, 1.0), (0.5, 0.5, 0.0), 9),
        ("to the south pole", (0.3, -0.9, 0.1), (0.0, 0.0, -1.0), 9),
        ("pole to pole", (0.0, 0.0, 1.0), (0.0, 0.0, -1.0), 12),
        ("across theta = +-pi", (-1.0, 0.05, 0.0), (-1.0, -0.05, 0.0), 21),
        ("one step", (0.0, 1.0, 0.0), (1.0, 0.0, 0.0), 1),
        ("two steps", (0.0, 1.0, 0.0), (1.0, 0.0, 0.0), 2),
        ("the longest span", (0.2, 0.3, 0.9), (-0.7, 0.1, -0.2), it.max_steps),
    ]
    out = [(name, it.setup(it.to_polar(a), it.to_polar(b), steps), pick()) for name, a, b, steps in named]
    for k in range(n):
        steps = r.randint(1, min(it.max_steps, 48))
        out.append((f"random span {k}", it.setup(it.to_polar(normal(r)), it.to_polar(normal(r)), steps), pick()))
    return out


@cocotb.test()
async def vinterp_matches_golden_model(dut):
    p = params()
    it = agr_golden.Interp.from_package(package())
    core = it.cordic
    r = rng()
    spans = spans_of(it, r, count(60))
    want, owner = [], []
    for k, (name, span, iters) in enumerate(spans):
        for row in it.span(span, iters):
            want.append(tuple(int(c) for c in row))
            owner.append(k)
    a, ib = core.angle_bits, p["cordic"]["ports"]["inputs"]["iters"]
    sb = p["config"]["step_bits"]
    cocotb.log.info("%s: %d spans, %d vectors", p["name"], len(spans), len(want))

    Clock(dut.clk, 10, unit="ns").start()
    dut.ce.value = 1
    dut.start.value = 0
    await reset(dut, dut.clk)

    got = []
    sent = 0
    idle = 0
    limit = 20 * (len(want) * (core.iterations + 2) + 100)
    for cycle in range(limit):
        await FallingEdge(dut.clk)
        ce = r.random() < 0.85
        dut.ce.value = int(ce)
        go = sent < len(spans) and not int(dut.busy.value) and r.random() < 0.7
        if go:
            _, (theta0, phi0, dtheta, dphi, steps), iters = spans[sent]
        else:
            theta0, phi0, dtheta, dphi, steps, iters = (r.getrandbits(w) for w in (a, a, it.dtheta_bits, it.dphi_bits, sb, ib))
        dut.start.value = int(go)
        drive(dut, theta0=(theta0, a), phi0=(phi0, a), dtheta=(dtheta, it.dtheta_bits), dphi=(dphi, it.dphi_bits), steps=(steps, sb), iters=(iters, ib))
        await RisingEdge(dut.clk)
        if ce and go:
            sent += 1
        await ReadOnly()
        if ce and int(dut.out_valid.value):
            got.append(xyz(dut))
        if sent == len(spans) and len(got) >= len(want) and not int(dut.busy.value):
            idle += 1
            if idle > 3 * settle_cycles(p["cordic"], core):
                break
    check("vector", got, want, lambda k: f"{spans[owner[k]][0]}, span {spans[owner[k]][1]}, iters {spans[owner[k]][2]}")
