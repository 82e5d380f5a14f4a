"""cocotb testbench of a generated 3D CORDIC package (pipelined: in_valid/out_valid;
iterative: start/busy/done), checked against the Python golden model agr_golden.Cordic of the
package's own configuration.

The inputs are the configuration's named hard cases (angle wrap at +-pi, the coarse-rotation
boundary, the poles, results of +-1, at every iteration count) and seeded random vectors; the
clock enable ce is dropped at random and the valid input pulses with gaps, with junk on the data
ports while it is low. Results must come out in order, one per input, equal to eval_batch."""

import cocotb
import numpy as np
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, ReadOnly, RisingEdge

import agr_golden
from agr_tb import check, count, drive, package, params, reset, rng, settle_cycles, xyz


def inputs_of(core: agr_golden.Cordic, r, n: int):
    """The hard cases, then n random vectors: (theta, phi, iters) lists."""
    cases = [(t, p, i) for _, t, p, i in core.hard_cases()]
    half = 1 << (core.angle_bits - 1)
    for _ in range(n):
        cases.append((r.randrange(-half, half), r.randint(-core.phi_max, core.phi_max), r.randint(core.rom_iterations, core.iterations)))
    return cases


@cocotb.test()
async def cordic_matches_golden_model(dut):
    p = params()
    core = agr_golden.Cordic.from_package(package())
    r = rng()
    vec = inputs_of(core, r, count(1000))
    t = np.array([v[0] for v in vec], dtype=np.int64)
    ph = np.array([v[1] for v in vec], dtype=np.int64)
    it = np.array([v[2] for v in vec], dtype=np.int64)
    want = [tuple(int(c) for c in row) for row in core.eval_batch(t, ph, it)]
    ports = p["ports"]["inputs"]
    a, ib, w = ports["theta"], ports["iters"], core.width
    pipelined = "in_valid" in ports
    cocotb.log.info("%s: %s core, %d vectors (%d hard cases)", p["name"], p["arch"], len(vec), len(core.hard_cases()))

    Clock(dut.clk, 10, unit="ns").start()
    dut.ce.value = 1
    (dut.in_valid if pipelined else dut.start).value = 0
    await reset(dut, dut.clk)

    got = []
    sent = 0
    idle = 0
    limit = 50 * (len(vec) + 100) * (1 if pipelined else core.iterations)
    for cycle in range(limit):
        await FallingEdge(dut.clk)
        ce = r.random() < 0.8
        dut.ce.value = int(ce)
        # A pipelined core takes a vector on every enabled edge; an iterative one while busy is low.
        ready = pipelined or not int(dut.busy.value)
        go = sent < len(vec) and ready and r.random() < 0.9
        if go:
            th, phi, iters = vec[sent]
        else:
            th, phi, iters = r.getrandbits(a), r.getrandbits(a), r.getrandbits(ib)
        (dut.in_valid if pipelined else dut.start).value = int(go)
        drive(dut, theta=(th, a), phi=(phi, a), iters=(iters, ib))
        await RisingEdge(dut.clk)
        if ce and go:
            sent += 1
        await ReadOnly()
        if ce and int((dut.out_valid if pipelined else dut.done).value):
            got.append(xyz(dut))
        if sent == len(vec) and len(got) >= len(vec):
            idle += 1
            if idle > 3 * settle_cycles(p, core):
                break
    check("vector", got, want, lambda k: f"theta {vec[k][0]}, phi {vec[k][1]}, iters {vec[k][2]}")
    assert all(-(1 << (w - 1)) <= c < (1 << (w - 1)) for row in got for c in row)
