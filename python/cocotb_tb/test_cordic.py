"""cocotb testbench of a generated 3D CORDIC package (pipelined: in_valid/out_valid;
iterative: start/busy/done), checked against the Python golden model agr_golden.Cordic of the
package's own configuration.

The inputs are the configuration's named hard cases (angle wrap at +-pi, the coarse-rotation
boundary, the poles, results of +-1, at every iteration count) and seeded random vectors; the
clock enable ce is dropped at random and the valid input pulses with gaps, with junk on the data
ports while it is low. Results must come out in order, one per input, equal to eval_batch; a
core with range handling (phi_range fold or clamp) also gets elevations beyond +-pi/2, and its
err output must equal the model's err()."""

import cocotb
import numpy as np
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, ReadOnly, RisingEdge

import agr_golden
from agr_golden.testbench import check, count, drive, package, params, reset, rng, settle_cycles, xyz


def inputs_of(core: agr_golden.Cordic, r, n: int, any_phi: bool):
    """The hard cases, then n random vectors: (theta, phi, iters) lists; with any_phi a
    quarter of the elevations are any port word."""
    cases = [(t, p, i) for _, t, p, i in core.hard_cases()]
    half = 1 << (core.angle_bits - 1)
    for _ in range(n):
        phi = r.randrange(-half, half) if any_phi and r.random() < 0.25 else r.randint(-core.phi_max, core.phi_max)
        cases.append((r.randrange(-half, half), phi, r.randint(core.rom_iterations, core.iterations)))
    return cases


@cocotb.test()
async def cordic_matches_golden_model(dut):
    p = params()
    core = agr_golden.Cordic.from_package(package())
    r = rng()
    has_err = "err" in p["ports"]["outputs"]
    vec = inputs_of(core, r, count(1000), has_err)
    t = np.array([v[0] for v in vec], dtype=np.int64)
    ph = np.array([v[1] for v in vec], dtype=np.int64)
    it = np.array([v[2] for v in vec], dtype=np.int64)
    want = [tuple(int(c) for c in row) for row in core.eval_batch(t, ph, it)]
    if has_err:
        want = [w_ + (int(core.err(v[0], v[1])),) for w_, v in zip(want, vec)]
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
            got.append(xyz(dut) + ((int(dut.err.value),) if has_err else ()))
        if sent == len(vec) and len(got) >= len(vec):
            idle += 1
            if idle > 3 * settle_cycles(p, core):
                break
    check("vector", got, want, lambda k: f"theta {vec[k][0]}, phi {vec[k][1]}, iters {vec[k][2]}")
    assert all(-(1 << (w - 1)) <= c < (1 << (w - 1)) for row in got for c in row[:3])
    assert not has_err or any(row[3] for row in got), "no vector raised err"
