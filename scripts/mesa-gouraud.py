#!/usr/bin/python3
"""agr's OpenGL-style Gouraud (`gouraud_specular = "vertex"`) against Mesa's fixed-function
Gouraud of the same scene.

Writes a UV sphere with analytic vertex normals (OBJ) and a scene that draws it Gouraud with a
specular material, renders it with `agr render` (both `gouraud_specular` choices) and with
Mesa (OSMesa, off-screen, legacy fixed-function lighting: GL_SMOOTH, one directional light,
infinite viewer, GL_SEPARATE_SPECULAR_COLOR), and prints the largest and mean per-channel
difference in 8-bit levels over the pixels that both cover and that are not on the
silhouette (where the two rasterizers' fill rules may differ).

Runs on Debian's own python3 (/usr/bin/python3, whose packages it uses). Needs libosmesa6, python3-opengl, python3-numpy and python3-pil (installed with
apt-get when missing and running as root). Usage: scripts/mesa-gouraud.py [AGR] [WORKDIR]
(AGR defaults to target/release/agr).
"""
import math
import os
import subprocess
import sys

APT = ["libosmesa6", "python3-opengl", "python3-numpy", "python3-pil"]


def ensure_packages():
    try:
        import numpy  # noqa: F401
        import PIL  # noqa: F401
        import OpenGL  # noqa: F401
        return
    except ImportError:
        pass
    if os.geteuid() != 0:
        sys.exit("mesa-gouraud: needs " + " ".join(APT) + " (apt-get install them, or run as root)")
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    subprocess.run(["apt-get", "install", "-y", "-qq"] + APT, check=True, env=env)


ensure_packages()
os.environ["PYOPENGL_PLATFORM"] = "osmesa"
import numpy as np  # noqa: E402
from OpenGL import GL, GLU, arrays  # noqa: E402
from OpenGL import osmesa  # noqa: E402
from PIL import Image  # noqa: E402

W, H = 320, 240
EYE, TARGET, FOV = (0.0, 0.0, 4.0), (0.0, 0.0, 0.0), 40.0
LIGHT = (0.4, 0.6, 1.0)
COLOR, KA, KD, KS, SHININESS, AMBIENT = (0.7, 0.45, 0.25), 0.15, 0.55, 0.3, 16.0, 1.0
SEG_U, SEG_V = 48, 24


def sphere():
    """Vertices (position = normal on the unit sphere) and triangles of a UV sphere."""
    verts = []
    for j in range(SEG_V + 1):
        th = math.pi * j / SEG_V
        for i in range(SEG_U + 1):
            ph = 2 * math.pi * i / SEG_U
            verts.append((math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph)))
    tris = []
    for j in range(SEG_V):
        for i in range(SEG_U):
            a, b = j * (SEG_U + 1) + i, j * (SEG_U + 1) + i + 1
            c, d = a + SEG_U + 1, b + SEG_U + 1
            if j > 0:
                tris.append((a, c, b))
            if j < SEG_V - 1:
                tris.append((b, c, d))
    return verts, tris


def write_scene(work, verts, tris, spec):
    with open(os.path.join(work, "sphere.obj"), "w") as f:
        for v in verts:
            f.write("v %.17f %.17f %.17f\n" % v)
        for v in verts:
            f.write("vn %.17f %.17f %.17f\n" % v)
        for t in tris:
            f.write("f %d//%d %d//%d %d//%d\n" % (t[0] + 1, t[0] + 1, t[1] + 1, t[1] + 1, t[2] + 1, t[2] + 1))
    path = os.path.join(work, "gouraud_%s.toml" % spec)
    with open(path, "w") as f:
        f.write("ambient = %g\n\n" % AMBIENT)
        f.write(
            "[camera]\nposition = [%g, %g, %g]\nlook_at = [%g, %g, %g]\nfov = %g\nviewport = [%d, %d]\n\n"
            % (EYE + TARGET + (FOV, W, H))
        )
        f.write('[[light]]\nkind = "directional"\ndirection = [%g, %g, %g]\n\n' % LIGHT)
        f.write('[[object]]\nname = "sphere"\nmesh = "sphere.obj"\nshading = "gouraud"\ngouraud_specular = "%s"\n' % spec)
        f.write("[object.material]\ncolor = [%g, %g, %g]\nka = %g\nkd = %g\nks = %g\nshininess = %g\n" % (COLOR + (KA, KD, KS, SHININESS)))
    return path


def agr_render(agr, scene, out):
    # agr render re-renders into a folder it wrote before and refuses any other.
    subprocess.run([agr, "render", scene, "--out", out], check=True, stdout=subprocess.DEVNULL)
    pngs = sorted(p for p in os.listdir(out) if p.endswith(".png"))
    return np.asarray(Image.open(os.path.join(out, pngs[0])).convert("RGB"), dtype=np.int32)


def mesa_render(verts, tris):
    ctx = osmesa.OSMesaCreateContextExt(osmesa.OSMESA_RGBA, 24, 0, 0, None)
    buf = arrays.GLubyteArray.zeros((H, W, 4))
    assert osmesa.OSMesaMakeCurrent(ctx, buf, GL.GL_UNSIGNED_BYTE, W, H)
    GL.glViewport(0, 0, W, H)
    GL.glClearColor(0, 0, 0, 1)
    GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
    GL.glEnable(GL.GL_DEPTH_TEST)
    GL.glMatrixMode(GL.GL_PROJECTION)
    GL.glLoadIdentity()
    GLU.gluPerspective(FOV, W / H, 0.01, 100.0)
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glLoadIdentity()
    GLU.gluLookAt(*(EYE + TARGET + (0.0, 1.0, 0.0)))
    GL.glShadeModel(GL.GL_SMOOTH)
    GL.glEnable(GL.GL_LIGHTING)
    GL.glEnable(GL.GL_LIGHT0)
    GL.glEnable(GL.GL_NORMALIZE)
    GL.glLightModelfv(GL.GL_LIGHT_MODEL_AMBIENT, (AMBIENT, AMBIENT, AMBIENT, 1.0))
    GL.glLightModeli(GL.GL_LIGHT_MODEL_LOCAL_VIEWER, GL.GL_FALSE)
    GL.glLightModeli(GL.GL_LIGHT_MODEL_COLOR_CONTROL, GL.GL_SEPARATE_SPECULAR_COLOR)
    n = math.sqrt(sum(c * c for c in LIGHT))
    GL.glLightfv(GL.GL_LIGHT0, GL.GL_POSITION, tuple(c / n for c in LIGHT) + (0.0,))
    GL.glLightfv(GL.GL_LIGHT0, GL.GL_AMBIENT, (0.0, 0.0, 0.0, 1.0))
    GL.glLightfv(GL.GL_LIGHT0, GL.GL_DIFFUSE, (1.0, 1.0, 1.0, 1.0))
    GL.glLightfv(GL.GL_LIGHT0, GL.GL_SPECULAR, (1.0, 1.0, 1.0, 1.0))
    GL.glMaterialfv(GL.GL_FRONT_AND_BACK, GL.GL_AMBIENT, tuple(KA * c for c in COLOR) + (1.0,))
    GL.glMaterialfv(GL.GL_FRONT_AND_BACK, GL.GL_DIFFUSE, tuple(KD * c for c in COLOR) + (1.0,))
    GL.glMaterialfv(GL.GL_FRONT_AND_BACK, GL.GL_SPECULAR, (KS, KS, KS, 1.0))
    GL.glMaterialf(GL.GL_FRONT_AND_BACK, GL.GL_SHININESS, SHININESS)
    GL.glBegin(GL.GL_TRIANGLES)
    for t in tris:
        for k in t:
            GL.glNormal3d(*verts[k])
            GL.glVertex3d(*verts[k])
    GL.glEnd()
    GL.glFinish()
    px = GL.glReadPixels(0, 0, W, H, GL.GL_RGB, GL.GL_UNSIGNED_BYTE)
    img = np.frombuffer(px, dtype=np.uint8).reshape(H, W, 3)[::-1].astype(np.int32)
    osmesa.OSMesaDestroyContext(ctx)
    return img


def compare(a, b):
    cover = (a.sum(axis=2) > 0) & (b.sum(axis=2) > 0)
    # Drop the silhouette: pixels with an uncovered 4-neighbour in either image.
    inner = cover.copy()
    for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        inner &= np.roll(cover, (dy, dx), axis=(0, 1))
    d = np.abs(a - b)[inner]
    return int(inner.sum()), int(d.max()), float(d.mean()), float((d > 2).mean() * 100)


def main():
    agr = sys.argv[1] if len(sys.argv) > 1 else "target/release/agr"
    work = sys.argv[2] if len(sys.argv) > 2 else "build/mesa-gouraud"
    os.makedirs(work, exist_ok=True)
    verts, tris = sphere()
    mesa = mesa_render(verts, tris)
    Image.fromarray(mesa.astype(np.uint8)).save(os.path.join(work, "mesa.png"))
    print("Mesa fixed-function Gouraud (OSMesa), %dx%d, UV sphere of %d triangles" % (W, H, len(tris)))
    for spec in ("vertex", "none"):
        scene = write_scene(work, verts, tris, spec)
        img = agr_render(agr, scene, os.path.join(work, "agr_" + spec))
        px, worst, mean, over2 = compare(img, mesa)
        print("agr gouraud_specular = %-8s against Mesa: %d pixels, max %d levels, mean %.3f, %.2f%% over 2 levels" % ('"%s"' % spec, px, worst, mean, over2))


if __name__ == "__main__":
    main()
