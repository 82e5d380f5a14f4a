"""cocotb testbench of agr's AXI4-Stream wrapper of the texture filter (`agr generate texture
--interface axis`), checked against the Python golden model agr_golden.TextureFilter of the
package's own configuration.

The streams run on aclk (7 ns), the filter on its clk_core from clk_full (10 ns) and clk_half
(20 ns), all unrelated. Each input beat carries its mode in s_axis_tuser (with pair and the
two tags): phases of trilinear and bilinear beats, so every phase boundary is a DVS switch in
mid-stream; named hard samples come first (weights 0 and 1 at both ends, black and white
texels, texels equal in their top bits). The packing comes from params.json (`interface`).
TVALID rises at random and holds its beat until the handshake; TREADY is random every clock.
Every output beat must be the next input beat's pixels in order: texel_a the trilinear or
bilinear pixel, texel_b the paired bilinear one (zero otherwise), m_axis_tuser {tag_b, tag_a,
b_valid, mode}; and the wrapper must hold a waiting beat until its handshake."""

import cocotb
from cocotb.clock import Clock

import agr_golden
from agr_golden.testbench import check, count, pack, package, params, rng, stream, unpack
from test_texture import hard_samples, pack_quad, random_quad, unpack_texel


def texture_beats(f, tw: int, r, n: int):
    """(tdata values, tuser) per input beat and the expected (texel_a, texel_b, tuser) per
    output beat."""
    b, ch, top = f.config["texel_bits"], f.channels, f.one - 1
    hard = hard_samples(f)
    mask = (1 << tw) - 1

    def sample(k):
        if k < len(hard):
            return hard[k]
        return random_quad(r, f), r.randint(0, top), r.randint(0, top)

    phase = max(1, n // 4)
    beats, want = [], []
    tag = 0
    for k in range(n):
        mode = (k // phase) % 2
        qa, xfa, yfa = sample(k)
        qb, xfb, yfb = sample(k)
        frac = r.choice([0, top, r.randint(0, top)])
        pair = r.random() < 0.6
        ta, tb = tag & mask, (tag + 1) & mask
        values = (pack_quad(qa, b, ch), xfa, yfa, pack_quad(qb, b, ch), xfb, yfb, frac)
        beats.append((values, mode | int(pair) << 1 | ta << 2 | tb << (2 + tw)))
        lane_b = bool(mode and pair)
        if mode == 0:
            pa = f.trilinear(qa, xfa, yfa, qb, xfb, yfb, frac)
        else:
            pa = f.bilinear(qa, xfa, yfa)
        pb = f.bilinear(qb, xfb, yfb) if lane_b else [0, 0, 0, 0]
        want.append((list(pa), list(pb), mode | int(lane_b) << 1 | ta << 2 | (tb if lane_b else 0) << (2 + tw)))
        tag += 2 if lane_b else 1
    return beats, want


@cocotb.test()
async def axis_texture_wrapper_matches_golden_model(dut):
    p = params()
    layout = p["interface"]
    assert layout["kind"] == "axis" and p["core"] == "texture", "run.py gives this testbench texture filters behind AXI4-Stream"
    f = agr_golden.TextureFilter.from_package(package())
    r = rng()
    b, ch, tw = f.config["texel_bits"], f.channels, p["tag_bits"]
    beats, want = texture_beats(f, tw, r, count(300))
    cocotb.log.info("%s: %d input beats, %d trilinear", p["name"], len(beats), sum(1 for _, u in beats if not u & 1))

    Clock(dut.aclk, 7, unit="ns").start()
    Clock(dut.clk_full, 10, unit="ns").start()
    Clock(dut.clk_half, 20, unit="ns").start()
    out = await stream(dut, r, layout, beats, len(want), "m_axis_tuser", reset_cycles=8, idle_cycles=60)
    got = []
    for data, user in out:
        ta, tb = unpack(layout["m_axis_tdata"], data)
        got.append((unpack_texel(ta, b, ch), unpack_texel(tb, b, ch), user))
    check("output beat", got, [tuple(w) for w in want], lambda k: f"beat {k} ({'bilinear' if want[k][2] & 1 else 'trilinear'})")
