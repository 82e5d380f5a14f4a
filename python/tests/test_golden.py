"""Tests of the agr_golden module (pytest): the bindings keep the golden model's meaning.

Batch and one-at-a-time agree; the error bound holds against the f64 reference on the hard
cases; configurations from keywords, dicts and packages are the same; errors are the module's
ConfigError / InputError naming the parameter; the interpolator's vectors are the CORDIC's at
the DDA's angles; the texture filter's batches equal its single samples and its counters count.
The cross-check against agr's own command line is in generator/tests/python.rs."""

import math
import random

import numpy as np
import pytest

import agr_golden as agr


@pytest.fixture(params=["paper", "accurate"])
def core(request):
    return agr.Cordic(preset=request.param)


def test_batch_equals_single(core):
    r = random.Random(7)
    half = 1 << (core.angle_bits - 1)
    n = 500
    t = np.array([r.randrange(-half, half) for _ in range(n)], dtype=np.int64)
    p = np.array([r.randint(-core.phi_max, core.phi_max) for _ in range(n)], dtype=np.int64)
    it = np.array([r.randint(core.rom_iterations, core.iterations) for _ in range(n)], dtype=np.int64)
    out = core.eval_batch(t, p, it)
    assert out.shape == (n, 3) and out.dtype == np.int64
    for k in range(n):
        assert tuple(out[k]) == core.eval(int(t[k]), int(p[k]), int(it[k]))
    # One iteration count for all is the same as that count per vector.
    k = core.modes[0]
    assert (core.eval_batch(t, p, k) == core.eval_batch(t, p, np.full(n, k, dtype=np.int64))).all()


def test_bound_holds_on_the_hard_cases(core):
    worst = {}
    for name, t, p, it in core.hard_cases():
        e = core.error_ulps(core.eval(t, p, it), t, p)
        worst[it] = max(worst.get(it, 0.0), e)
    assert set(worst) == set(range(core.rom_iterations, core.iterations + 1))
    for it, e in worst.items():
        assert e <= core.bound(it)["ulps"], f"iters {it}: {e} ulps above the bound"


def test_saturates_at_plus_minus_one(core):
    top = (1 << (core.width - 1)) - 1
    # The poles: z is +-1 exactly, saturated to the largest code, never wrapped.
    assert core.eval(0, core.phi_max)[2] == top
    assert core.eval(0, -core.phi_max)[2] == -top - 1 or core.eval(0, -core.phi_max)[2] == -top
    assert core.eval(0, 0)[0] == top


def test_reference_is_the_unit_vector(core):
    x, y, z = core.reference(core.theta_to_raw(0.5), core.phi_to_raw(-0.25))
    th, ph = core.raw_to_radians(core.theta_to_raw(0.5)), core.raw_to_radians(core.phi_to_raw(-0.25))
    assert math.isclose(x, math.cos(ph) * math.cos(th)) and math.isclose(y, math.cos(ph) * math.sin(th)) and math.isclose(z, math.sin(ph))


def test_configurations_agree():
    a = agr.Cordic(preset="paper")
    b = agr.Cordic.from_config(a.config)
    assert a.config == b.config and a.config_hash == b.config_hash
    c = agr.Cordic(preset="paper", rom_iterations=4)
    assert c.rom_iterations == 4 and c.config_hash != a.config_hash
    w = agr.Cordic(width=12)
    assert w.width == 12 and w.bound()["faithful"]
    assert dict(a.parameters)["width"] == "10"


def test_errors_name_the_parameter():
    with pytest.raises(agr.ConfigError, match="`width`"):
        agr.Cordic(width=99)
    with pytest.raises(agr.ConfigError, match="`adder`"):
        agr.Cordic(preset="paper", adder="ripple")
    with pytest.raises(agr.ConfigError, match="preset or a width"):
        agr.Cordic()
    with pytest.raises(agr.ConfigError, match="unknown field `widht`, expected one of .*`guard_bits`"):
        agr.Cordic(widht=12)
    with pytest.raises(agr.ConfigError, match="`width`: invalid type"):
        agr.Cordic(width="12")
    c = agr.Cordic(preset="paper")
    with pytest.raises(agr.InputError, match="`phi`"):
        c.eval(0, 2 * c.phi_max)
    with pytest.raises(agr.InputError, match="`phi`"):
        agr.Cordic(preset="paper", phi_range="unchecked").eval(0, c.phi_max + 1)
    with pytest.raises(agr.InputError, match="vector 2"):
        c.eval_batch(np.zeros(3, dtype=np.int64), np.array([0, 0, 5000], dtype=np.int64))
    with pytest.raises(agr.InputError, match="`iters`"):
        c.bound(99)
    assert issubclass(agr.ConfigError, ValueError) and issubclass(agr.InputError, ValueError)


def test_interp_vectors_are_the_cordic_at_the_dda_angles():
    it = agr.Interp(preset="paper")
    c = it.cordic
    for a, b, steps in [((1, 0, 0), (0, 1, 0), 7), ((0.3, 0.3, 0.9), (0.3, 0.3, 0.9), 5), ((1, 0, 0), (-1, 0, 0), 9), ((0, 0, 1), (0.5, -0.5, 0.2), 4), ((0, 1, 0), (1, 0, 0), 1)]:
        span = it.setup(it.to_polar(a), it.to_polar(b), steps)
        assert span[4] == steps
        for iters in c.modes:
            out = it.span(span, iters)
            assert out.shape == (steps, 3)
            for k in range(steps):
                assert tuple(out[k]) == c.eval(*it.step_angles(span, k), iters)
    # Identical endpoints: no increment, every vector the same.
    s = it.setup(it.to_polar((0.3, 0.3, 0.9)), it.to_polar((0.3, 0.3, 0.9)), 5)
    assert s[2] == 0 and s[3] == 0
    with pytest.raises(agr.InputError, match="`steps`"):
        it.setup(it.to_polar((1, 0, 0)), it.to_polar((0, 1, 0)), it.max_steps + 1)
    with pytest.raises(agr.InputError, match="`dtheta`"):
        it.span((0, 0, 1 << it.dtheta_bits, 0, 3))
    with pytest.raises(agr.InputError, match="`normal`"):
        it.to_polar((float("nan"), 0, 1))


@pytest.mark.parametrize("preset", ["paper", "paper-reduced", "lerp8"])
def test_texture_batches_equal_single_samples(preset):
    f = agr.TextureFilter(preset=preset)
    r = random.Random(3)
    n = 200
    m, top = f.texel_max, f.one - 1
    ta = np.array([[[r.randint(0, m) for _ in range(4)] for _ in range(4)] for _ in range(n)], dtype=np.int64)
    tb = np.array([[[r.randint(0, m) for _ in range(4)] for _ in range(4)] for _ in range(n)], dtype=np.int64)
    xa, ya, xb, yb, lf = (np.array([r.choice([0, top, r.randint(0, top)]) for _ in range(n)], dtype=np.int64) for _ in range(5))
    bil = f.bilinear_batch(ta, xa, ya)
    tri = f.trilinear_batch(ta, xa, ya, tb, xb, yb, lf)
    assert bil.shape == (n, 4) and tri.shape == (n, 4)
    g = agr.TextureFilter(preset=preset)
    for k in range(n):
        assert list(bil[k]) == g.bilinear(ta[k].tolist(), int(xa[k]), int(ya[k]))
        assert list(tri[k]) == g.trilinear(ta[k].tolist(), int(xa[k]), int(ya[k]), tb[k].tolist(), int(xb[k]), int(yb[k]), int(lf[k]))
    # Weight 1 on one texel returns it (xf = yf = 0 selects T0 without reductions).
    q = [[r.randint(0, m) for _ in range(4)] for _ in range(4)]
    if preset != "paper-reduced":
        assert g.bilinear(q, 0, 0) == q[0]
    cnt = g.counters
    assert cnt["bilinear_samples"] == n + (preset != "paper-reduced") and cnt["trilinear_samples"] == n
    assert cnt["bilinear_units"] == 3 * n + (preset != "paper-reduced")
    g.reset_counters()
    assert g.counters["bilinear_units"] == 0


def test_texture_errors_name_the_field():
    f = agr.TextureFilter(preset="paper")
    q = [[0] * 4 for _ in range(4)]
    with pytest.raises(agr.InputError, match="`xf`"):
        f.bilinear(q, f.one, 0)
    q[1][2] = f.texel_max + 1
    with pytest.raises(agr.InputError, match="`texels`"):
        f.bilinear(q, 0, 0)
    with pytest.raises(agr.ConfigError, match="`k`"):
        agr.TextureFilter(k=2.0)
    with pytest.raises(agr.ConfigError, match="`arith`"):
        agr.TextureFilter(arith="lerp8", msbs=3)


def test_batches_take_any_integer_array_or_list(core):
    r = random.Random(3)
    half = 1 << (core.angle_bits - 1)
    t = [r.randrange(-half, half) for _ in range(50)]
    p = [r.randint(-core.phi_max, core.phi_max) for _ in range(50)]
    want = core.eval_batch(np.array(t, dtype=np.int64), np.array(p, dtype=np.int64))
    assert (core.eval_batch(t, p) == want).all()
    assert (core.eval_batch(np.array(t, dtype=np.int32), np.array(p, dtype=np.int32)) == want).all()
    assert (core.eval_batch(tuple(t), p, [core.iterations] * 50) == want).all()
    small = np.array([3, 200, 7], dtype=np.uint8)
    assert (core.eval_batch(small, np.zeros(3, dtype=np.uint16), np.uint8(core.iterations)) == core.eval_batch([3, 200, 7], [0, 0, 0])).all()
    with pytest.raises(agr.InputError, match="`theta`.*integers"):
        core.eval_batch(np.array([0.5]), [0])
    with pytest.raises(agr.InputError, match="`phi`.*dimension"):
        core.eval_batch([0], [[0]])
    with pytest.raises(agr.InputError, match="`theta`"):
        core.eval_batch(np.array([2**64 - 1], dtype=np.uint64), [0])


def test_every_bad_scalar_input_is_an_input_error(core):
    for bad in [(0, 0, -1), (0, 0, 2**40), (0.5, 0), (0, "1"), (2**70, 0), (True, 0)]:
        with pytest.raises(agr.InputError):
            core.eval(*bad)
    top = 1 << (core.width - 1)
    assert core.output_value(top - 1) == (top - 1) / top
    for raw in [top, -top - 1]:
        with pytest.raises(agr.InputError, match="`raw`"):
            core.output_value(raw)
        with pytest.raises(agr.InputError, match="`y`"):
            core.error_ulps((0, raw, 0), 0, 0)
    with pytest.raises(agr.InputError, match="`phi`"):
        core.error_ulps((0, 0, 0), 0, 2 * core.phi_max)
    # numpy integers are integers.
    assert core.eval(np.int32(5), np.int16(-3), np.uint8(core.iterations)) == core.eval(5, -3)


def test_texels_outside_their_width_are_input_errors():
    f = agr.TextureFilter(preset="paper")
    for v in [-1, 70000]:
        q = [[0] * 4 for _ in range(4)]
        q[2][1] = v
        with pytest.raises(agr.InputError, match="`texels`"):
            f.bilinear(q, 0, 0)
        with pytest.raises(agr.InputError, match="`texels`"):
            f.bilinear_batch(np.array([q]), [0], [0])
    with pytest.raises(agr.InputError, match="`xf`"):
        f.bilinear([[0] * 4 for _ in range(4)], -1, 0)
    # Any integer dtype: uint8 texels filter as int64 ones do.
    q = np.full((2, 4, 4), 9, dtype=np.uint8)
    assert (f.bilinear_batch(q, np.array([1, 2], dtype=np.int32), [3, 4]) == f.bilinear_batch(q.astype(np.int64), np.array([1, 2]), np.array([3, 4]))).all()


def test_to_polar_takes_a_list_a_tuple_or_an_array():
    it = agr.Interp(preset="paper")
    want = it.to_polar((0.3, -0.2, 0.9))
    assert it.to_polar([0.3, -0.2, 0.9]) == want and it.to_polar(np.array([0.3, -0.2, 0.9])) == want
    with pytest.raises(agr.InputError, match="`normal`"):
        it.to_polar([1.0, 0.0])


@pytest.fixture(params=["paper", "accurate"])
def cascade(request):
    return agr.Cascade(preset=request.param)


def test_cascade_batch_equals_single_and_the_bound_holds_on_the_hard_cases(cascade):
    r = random.Random(11)
    half = 1 << (cascade.angle_bits - 1)
    t = [r.randrange(-half, half) for _ in range(200)]
    p = [r.randint(-cascade.phi_max, cascade.phi_max) for _ in range(200)]
    it = [r.choice(cascade.modes) for _ in range(200)]
    out = cascade.eval_batch(np.array(t, dtype=np.int32), p, it)
    assert out.shape == (200, 3)
    for k in range(200):
        assert tuple(out[k]) == cascade.eval(t[k], p[k], it[k])
    worst = {}
    for name, th, ph, n in cascade.hard_cases():
        if 1 <= n <= cascade.iterations and (cascade.has_iters or n == cascade.iterations):
            worst[n] = max(worst.get(n, 0.0), cascade.error_ulps(th, ph, n))
    for n, e in worst.items():
        assert e <= cascade.bound(n)["ulps"], f"{n}: {e}"


def test_cascade_modes_and_errors():
    paper = agr.Cascade(preset="paper")
    assert paper.modes == [6, 8, 10] and paper.has_iters
    assert paper.eval(700, -300, 6) != paper.eval(700, -300, 10)
    acc = agr.Cascade(preset="accurate")
    assert not acc.has_iters and acc.modes == [acc.iterations]
    with pytest.raises(agr.InputError, match="`iters`"):
        acc.eval(0, 0, 6)
    with pytest.raises(agr.InputError, match="`iters`"):
        paper.eval(0, 0, -1)
    with pytest.raises(agr.ConfigError, match="`modes`"):
        agr.Cascade(preset="paper", modes=[12])
    m = agr.Cascade(width=12, modes=[4, 8])
    assert m.modes == [4, 8] and agr.Cascade.from_config(m.config).config_hash == m.config_hash


def test_objects_pickle_and_compare_equal():
    import pickle
    for obj in [agr.Cordic(preset="paper"), agr.Cascade(preset="paper"), agr.Interp(preset="paper"), agr.TextureFilter(preset="paper")]:
        back = pickle.loads(pickle.dumps(obj))
        assert back == obj and back.config == obj.config, type(obj)
        assert obj != 3
    assert agr.Cordic(preset="paper") != agr.Cordic(preset="accurate")
    assert hash(agr.Cordic(preset="paper")) == hash(agr.Cordic(preset="paper"))
    assert len({agr.Cascade(preset="paper"), agr.Cascade(preset="paper"), agr.Cascade(preset="accurate")}) == 2
    # A filter's counters travel with it and take part in equality.
    f = agr.TextureFilter(preset="paper")
    f.bilinear([[9] * 4 for _ in range(4)], 3, 5)
    g = pickle.loads(pickle.dumps(f))
    assert g.counters == f.counters and g == f and g != agr.TextureFilter(preset="paper")
    # The pickled core answers as the original.
    c = agr.Cordic(preset="paper")
    assert pickle.loads(pickle.dumps(c)).eval(700, -300, 8) == c.eval(700, -300, 8)


def test_vectorised_conversions_reference_and_error(core):
    th = np.linspace(-3.1, 3.1, 41)
    ph = np.linspace(-1.5, 1.5, 41)
    t, p = core.theta_to_raw_batch(th), core.phi_to_raw_batch(list(ph))
    assert t.dtype == np.int64 and list(t) == [core.theta_to_raw(v) for v in th]
    assert list(p) == [core.phi_to_raw(v) for v in ph]
    ref = core.reference_batch(t, p)
    assert ref.shape == (41, 3) and all(tuple(ref[k]) == core.reference(int(t[k]), int(p[k])) for k in range(41))
    out = core.eval_batch(t, p)
    e = core.error_ulps_batch(out, t, p)
    assert list(e) == [core.error_ulps(tuple(int(v) for v in out[k]), int(t[k]), int(p[k])) for k in range(41)]
    assert (e <= core.bound()["ulps"]).all()
    with pytest.raises(agr.InputError, match="value 1"):
        core.phi_to_raw_batch([0.0, float("nan")])
    with pytest.raises(agr.InputError, match="`out`"):
        core.error_ulps_batch(out[:3], t, p)



def test_the_type_stubs_cover_the_module_and_ship_with_it():
    import ast
    import os
    stub = os.path.join(os.path.dirname(__file__), "..", "pysrc", "agr_golden", "__init__.pyi")
    tree = ast.parse(open(stub).read())
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    # (`agr_golden.agr_golden` is the extension module the package wraps.)
    public = {n for n in dir(agr) if not n.startswith("_")} - {"agr_golden", "testbench"}
    assert public <= set(classes) | {"IntArray"}, public - set(classes)
    for name in ["Cordic", "Cascade", "Interp", "TextureFilter", "Sampler"]:
        stubbed = {f.name for f in classes[name].body if isinstance(f, ast.FunctionDef)}
        methods = {m for m in dir(getattr(agr, name)) if not m.startswith("_")}
        assert methods <= stubbed, (name, methods - stubbed)
        assert stubbed - {"__init__", "__eq__", "__hash__"} <= methods, (name, stubbed - methods)
    # The installed module carries the stubs and the marker.
    here = os.path.dirname(agr.__file__)
    assert os.path.isfile(os.path.join(here, "py.typed")) and any(f.endswith(".pyi") for f in os.listdir(here)), os.listdir(here)
    # Every public function and class has a docstring.
    assert agr.__doc__
    for name in ["Cordic", "Cascade", "Interp", "TextureFilter", "Sampler"]:
        cls = getattr(agr, name)
        assert cls.__doc__, name
        for m in dir(cls):
            if not m.startswith("_"):
                assert getattr(cls, m).__doc__, f"{name}.{m} has no docstring"


@pytest.mark.parametrize("preset", ["paper", "accurate"])
def test_out_of_range_elevations_fold_or_clamp_and_raise_err(preset):
    core = agr.Cordic(preset=preset)
    pm = core.phi_max
    half, full = 2 * pm, 4 * pm

    def wrap(v):
        return (v + half) % full - half

    assert not core.err(5, pm) and not core.err(5, -pm)
    clamp = agr.Cordic(preset=preset, phi_range="clamp")
    unchecked = agr.Cordic(preset=preset, phi_range="unchecked")
    for theta in [0, 3, -half, half // 2 + 1]:
        for phi in [pm + 1, -pm - 1, pm + pm // 2, half - 1, -half]:
            assert core.err(theta, phi) and clamp.err(theta, phi)
            # Fold: the same point, (theta + pi, +-pi - phi); clamp: the nearer pole.
            assert core.eval(theta, phi) == core.eval(wrap(theta + half), wrap(half - phi))
            assert clamp.eval(theta, phi) == clamp.eval(theta, pm if phi > 0 else -pm)
            with pytest.raises(agr.InputError, match="`phi`"):
                unchecked.eval(theta, phi)
            assert not unchecked.err(theta, 0)


def test_sampler_answers_and_errors():
    import os
    tex = os.path.join(os.path.dirname(__file__), "..", "..", "data", "brick.png")
    sm = agr.Sampler(tex)
    a = sm.sample(0.25, 0.75, lod=1.5)
    assert a["levels"]["filter"] == "trilinear" and a["levels"]["level"] == 1
    assert a["footprint"]["filter"] == "trilinear" and len(a["exact"]) == sm.config["channels"]
    # The bit-exact texel stays within the unit's bound of the f64 reference.
    unit = agr.TextureFilter.from_config(sm.config)
    assert all(abs(a["rgba"][c] - a["exact"][c]) <= unit.trilinear_bound for c in range(len(a["exact"])))
    assert sm.levels > 1 and sm.converted is None
    other = 4 if sm.config["channels"] == 1 else 1
    assert agr.Sampler(tex, channels=other).converted
    with pytest.raises(agr.ConfigError, match="`filter`"):
        agr.Sampler(tex, filter="nearest")
    with pytest.raises(agr.InputError, match="`lod`"):
        sm.sample(0.5, 0.5, lod=1.0, ds_dx=0.1)
    with pytest.raises(agr.InputError, match="`s`"):
        sm.sample(float("nan"), 0.5, lod=0.0)
    with pytest.raises(agr.InputError, match="`texture`"):
        agr.Sampler(tex + ".missing")


def test_the_cocotb_helpers_are_installed_with_the_module_and_pack_as_params_json_says():
    import os
    from agr_golden import testbench as tb
    # Installed beside the extension module, not read from the source tree.
    assert os.path.dirname(tb.__file__) == os.path.dirname(agr.__file__)
    assert tb.__doc__ and all(getattr(tb, n).__doc__ for n in tb.__all__)
    # A stream word: each field at its lsb, sign-extended to whole bytes; unpack undoes it.
    fields = [{"name": "theta", "lsb": 0, "bits": 12, "signed": True}, {"name": "phi", "lsb": 16, "bits": 12, "signed": True}]
    word = tb.pack(fields, (-1, 5))
    assert word == 0x0005FFFF
    assert tb.unpack(fields, word) == (-1, 5)
    layout = {"s_axis_tuser": [{"name": "iters", "lsb": 0, "bits": 4}, {"name": "user", "lsb": 4, "bits": 3}]}
    assert (tb.field_bits(layout, "s_axis_tuser", "user"), tb.field_bits(layout, "s_axis_tuser", "err")) == (3, 0)
    assert tb.bits(-2, 4) == 0b1110
