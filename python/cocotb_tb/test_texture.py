"""cocotb testbench of a generated texture-filter package (the dual bilinear unit with the
paper's DVS mode switch), checked against the Python golden model agr_golden.TextureFilter of
the package's own configuration.

clk_full and clk_half (half rate) run free; the unit's clk_core comes from its clock
multiplexer. Beats are driven on clk_core with random gaps: trilinear beats (mode 0), then a
switch to bilinear mode (mode_req = 1) with single and paired pixels, then back, and so on,
with named hard cases among them (weights 0 and 1 at both ends, the LOD fraction 0 and its
largest value, black and white texels, texels equal in their high bits for the merge
reduction). A beat counts as taken on a clk_core edge with in_valid and in_ready; the mode it is
filtered in is the unit's mode at that edge. Every taken beat's pixels must come out in order
with their tags, equal to bilinear/trilinear of the golden model: none lost, duplicated or
reordered across a switch."""

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ReadOnly, RisingEdge

import agr_golden
from agr_golden.testbench import check, count, package, params, rng


def pack_quad(q, b: int, channels: int) -> int:
    """texels [T0..T3][channel] as the texels port: T0 in the low bits, channel 0 lowest,
    `channels` channels of b bits per texel."""
    v = 0
    for i in range(4):
        for c in range(channels):
            v |= q[i][c] << (b * (channels * i + c))
    return v


def unpack_texel(v: int, b: int, channels: int):
    return [(v >> (b * c)) & ((1 << b) - 1) if c < channels else 0 for c in range(4)]


def random_quad(r, f: agr_golden.TextureFilter):
    m, ch = f.texel_max, f.channels
    return [[r.randint(0, m) if c < ch else 0 for c in range(4)] for _ in range(4)]


def hard_samples(f: agr_golden.TextureFilter):
    """(quad, xf, yf) named hard cases: fractions 0 and 2^F - 1 at both ends, black and white
    texels, texels equal in their top bits (the merge reduction's case)."""
    m, ch, top = f.texel_max, f.channels, f.one - 1
    fill = lambda vals: [[vals[i] if c < ch else 0 for c in range(4)] for i in range(4)]
    quads = [fill([0, 0, 0, 0]), fill([m, m, m, m]), fill([0, m, m, 0]), fill([m - 1, m, m - 2, m - 3]), fill([m, 0, 0, m])]
    return [(q, xf, yf) for q in quads for xf in (0, top) for yf in (0, top)]


@cocotb.test()
async def texture_matches_golden_model(dut):
    p = params()
    f = agr_golden.TextureFilter.from_package(package())
    r = rng()
    b, ch, fb = f.config["texel_bits"], f.channels, f.config["frac_bits"]
    tw = p["tag_bits"]
    n = count(400)
    hard = hard_samples(f)
    top = f.one - 1

    def sample(k):
        if k < len(hard):
            return hard[k]
        return random_quad(r, f), r.randint(0, top), r.randint(0, top)

    Clock(dut.clk_full, 10, unit="ns").start()
    Clock(dut.clk_half, 20, unit="ns").start()
    dut.in_valid.value = 0
    dut.mode_req.value = 0
    dut.in_pair.value = 0
    dut.rst.value = 1
    for _ in range(4):
        await RisingEdge(dut.clk_full)
    dut.rst.value = 0

    want_a, want_b, what_a, what_b = [], [], [], []
    got_a, got_b = [], []

    async def monitor():
        while True:
            await RisingEdge(dut.clk_core)
            await ReadOnly()
            if int(dut.out_valid_a.value):
                got_a.append((int(dut.out_tag_a.value), unpack_texel(int(dut.texel_a.value), b, ch)))
            if int(dut.out_valid_b.value):
                got_b.append((int(dut.out_tag_b.value), unpack_texel(int(dut.texel_b.value), b, ch)))

    cocotb.start_soon(monitor())

    # Phases of beats: trilinear, bilinear, trilinear, bilinear; the mode request flips
    # between them while beats keep coming.
    phase_len = max(1, n // 4)
    tag = 0
    k = 0
    beat = None
    taken_modes = {0: 0, 1: 0}
    cycles = 0
    while k < n or beat is not None:
        cycles += 1
        assert cycles < 200 * (n + 50), "the unit stopped taking beats"
        if beat is None and k < n:
            qa, xfa, yfa = sample(k)
            qb, xfb, yfb = sample(k)
            frac = r.choice([0, top, r.randint(0, top)])
            pair = r.random() < 0.6
            beat = (tag, qa, xfa, yfa, qb, xfb, yfb, frac, pair)
            tag = (tag + 2) % (1 << tw)
        dut.mode_req.value = (k // phase_len) % 2
        valid = beat is not None and r.random() < 0.85
        if beat is not None:
            t, qa, xfa, yfa, qb, xfb, yfb, frac, pair = beat
            dut.tag_a.value = t
            dut.tag_b.value = t + 1
            dut.texels_a.value = pack_quad(qa, b, ch)
            dut.xf_a.value, dut.yf_a.value = xfa, yfa
            dut.texels_b.value = pack_quad(qb, b, ch)
            dut.xf_b.value, dut.yf_b.value = xfb, yfb
            dut.lod_frac.value = frac
            dut.in_pair.value = int(pair)
        dut.in_valid.value = int(valid)
        await RisingEdge(dut.clk_core)
        # The handshake as the unit saw it on this edge (values before the edge).
        if valid and int(dut.in_ready.value):
            mode = int(dut.mode.value)
            taken_modes[mode] += 1
            t, qa, xfa, yfa, qb, xfb, yfb, frac, pair = beat
            if mode == 0:
                want_a.append((t, f.trilinear(qa, xfa, yfa, qb, xfb, yfb, frac)))
                what_a.append(f"beat {k}, trilinear, tag {t}")
            else:
                want_a.append((t, f.bilinear(qa, xfa, yfa)))
                what_a.append(f"beat {k}, bilinear, tag {t}")
                if pair:
                    want_b.append((t + 1, f.bilinear(qb, xfb, yfb)))
                    what_b.append(f"beat {k}, bilinear pair, tag {t + 1}")
            beat = None
            k += 1
    dut.in_valid.value = 0
    for _ in range(4 * (p["latency"] + p["settle_cycles"] + 4)):
        await RisingEdge(dut.clk_half)
    cocotb.log.info("%s: %d beats taken (%d trilinear, %d bilinear), %d + %d pixels out", p["name"], k, taken_modes[0], taken_modes[1], len(got_a), len(got_b))
    assert taken_modes[0] > 0 and taken_modes[1] > 0, "both modes must have run"
    check("pixel a", [list(x) for x in got_a], [[t, list(v)] for t, v in want_a], lambda i: what_a[i])
    check("pixel b", [list(x) for x in got_b], [[t, list(v)] for t, v in want_b], lambda i: what_b[i])
