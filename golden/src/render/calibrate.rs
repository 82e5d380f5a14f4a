//! Calibration of the perception controller from rendered frames (`agr hvp calibrate`): the
//! paper derives its thresholds from PSNR over a range of distances and speeds (Figs. 7, 9
//! and 16) and writes them as a control map per object (section 5.3); this does the same on
//! the golden renderer, with the project's energy model.
//!
//! For each group of objects that look the same (mesh, material, texture, shading, normals,
//! CORDIC core, orientation and forcing), and each cell of a grid of distance x screen speed:
//! the object alone in the scene's camera, light and motion blur, its bounding-box centre on
//! the view axis at that distance, moving across the view (along the camera's right vector,
//! without its own spin) at that many pixels per frame; frame 0 rendered as the full-quality
//! reference and in every candidate mode (each Decision the rules can make: Gouraud or not,
//! Fast Phong or not for a Phong object with k_s > 0, each of the rules' CORDIC iterations for
//! CORDIC normals, bilinear or trilinear for a texture; the object's forcing applied; modes
//! that render the same object once). The error is measured over the object's screen region
//! (the bounding box of the pixels any of those frames draws differently from the background,
//! grown by SSIM's window radius), with PSNR and SSIM ([`crate::render::frame`]) and the visible
//! PSNR at the cell's retinal velocity ([`crate::render::visible`]: the error weighted band by
//! band with the controller's own CSF); measured over
//! its own region, a cell's error bounds what the object adds to a frame of many objects.
//!
//! The controller looks an observation up in the cell of the grid point at or below it
//! ([`crate::hvp::ControlMap::cell`]): the cell of point (d_i, s_j) covers distances d_i to
//! d_i+1 and speeds s_j to s_j+1 (to infinity past the last). The error is not monotone in
//! either (a nearer object's region is larger, so a highlight lost is a smaller part of it), so
//! the cell picks the mode of least energy (the scene's energy model, over the object's frame
//! at the cell's own point) that meets the target at every grid point of the cell's corners;
//! if none does, the full-quality mode, marked as not meeting it.

use glam::DVec3;
use rayon::prelude::*;
use serde::Serialize;

use crate::hvp::{degrees_per_second, ControlMap, Decision, MapShading, Mode, Rules};
use crate::render::visible::visible_psnr;
use crate::render::{Frame, Rect};
use crate::renderer::{render_frame, to_frame, RenderOptions};
use crate::scene::{Object, Scene};

use super::adaptive::{apply, cordic_iters_of, modes_of, reference_work, work};

/// The grid of a calibration: rows by distance (world units), columns by screen speed
/// (pixels per frame), both increasing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Grid {
    pub distances: Vec<f64>,
    pub speeds: Vec<f64>,
}

impl Grid {
    /// Table 1's distances (5 to 80 world units) and speeds from still to 40 pixels per frame.
    pub fn paper() -> Grid {
        Grid { distances: vec![5.0, 10.0, 20.0, 40.0, 80.0], speeds: vec![0.0, 2.5, 5.0, 10.0, 20.0, 40.0] }
    }

    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [("distances", &self.distances), ("speeds", &self.speeds)] {
            if v.is_empty() || v.iter().any(|x| !x.is_finite() || *x < 0.0) || v.windows(2).any(|w| !(w[1] > w[0])) {
                return Err(format!("invalid parameter `{name}`: {v:?} must be non-empty, non-negative, finite and increasing"));
            }
        }
        if self.distances[0] <= 0.0 {
            return Err("invalid parameter `distances`: the first distance must be positive".into());
        }
        Ok(())
    }
}

/// The quality a cell's mode must keep against the full-quality reference.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Target {
    pub min_psnr_db: Option<f64>,
    pub min_ssim: Option<f64>,
    /// The visible PSNR ([`crate::render::visible`]) at the cell's speed.
    pub min_visible_psnr_db: Option<f64>,
}

impl Target {
    pub fn validate(&self) -> Result<(), String> {
        if self.min_psnr_db.is_none() && self.min_ssim.is_none() && self.min_visible_psnr_db.is_none() {
            return Err("invalid parameter `min-psnr` / `min-ssim` / `min-visible-psnr`: give a target (at least one of them)".into());
        }
        for (name, v) in [("min-psnr", self.min_psnr_db), ("min-visible-psnr", self.min_visible_psnr_db)] {
            if v.is_some_and(|p| !(p.is_finite() && p > 0.0)) {
                return Err(format!("invalid parameter `{name}`: must be a positive number of dB"));
            }
        }
        if self.min_ssim.is_some_and(|s| !(s > 0.0 && s <= 1.0)) {
            return Err("invalid parameter `min-ssim`: must be in (0, 1]".into());
        }
        Ok(())
    }

    pub fn met(&self, psnr_db: f64, ssim: f64, visible_psnr_db: f64) -> bool {
        self.min_psnr_db.is_none_or(|p| psnr_db >= p) && self.min_ssim.is_none_or(|s| ssim >= s) && self.min_visible_psnr_db.is_none_or(|p| visible_psnr_db >= p)
    }
}

impl std::fmt::Display for Target {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut parts = Vec::new();
        if let Some(p) = self.min_psnr_db {
            parts.push(format!("PSNR >= {p} dB"));
        }
        if let Some(s) = self.min_ssim {
            parts.push(format!("SSIM >= {s}"));
        }
        if let Some(p) = self.min_visible_psnr_db {
            parts.push(format!("visible PSNR >= {p} dB"));
        }
        f.write_str(&parts.join(" and "))
    }
}

/// One candidate mode of a cell, measured.
#[derive(Clone, Debug, Serialize)]
pub struct Measured {
    pub mode: Mode,
    /// Over the object's region; infinite (JSON null) when equal to the reference.
    pub psnr_db: f64,
    pub ssim: f64,
    /// The visible PSNR at the cell's retinal velocity ([`crate::render::visible`]).
    pub visible_psnr_db: f64,
    /// The object's frame in this mode and at full quality, in adder units.
    pub energy: f64,
    pub energy_reference: f64,
    pub meets: bool,
}

impl Measured {
    /// The mode's energy, % of full quality (None when the full-quality frame costs nothing).
    pub fn energy_pct(&self) -> Option<f64> {
        (self.energy_reference > 0.0).then(|| 100.0 * self.energy / self.energy_reference)
    }
}

/// One cell of a group's map.
#[derive(Clone, Debug, Serialize)]
pub struct Cell {
    pub distance: f64,
    pub speed_px: f64,
    /// The object's screen region (None: the object draws nothing at this cell).
    pub region: Option<Rect>,
    /// Every candidate, the full-quality mode first (the same modes at every cell of a group).
    pub candidates: Vec<Measured>,
    /// The index of the mode picked.
    pub chosen: usize,
    /// Whether the mode picked meets the target at every corner of the cell (false only when
    /// even full quality does not).
    pub met: bool,
}

impl Cell {
    pub fn mode(&self) -> &Measured {
        &self.candidates[self.chosen]
    }

    /// Whether the picked mode meets the target at the cell's corners.
    pub fn met(&self) -> bool {
        self.met
    }
}

/// The map of one group of objects.
#[derive(Clone, Debug, Serialize)]
pub struct GroupCalibration {
    pub objects: Vec<String>,
    /// Rows by distance, columns by speed.
    pub cells: Vec<Vec<Cell>>,
}

impl GroupCalibration {
    /// The control map the controller loads.
    pub fn map(&self, grid: &Grid) -> ControlMap {
        ControlMap {
            objects: self.objects.clone(),
            distances: grid.distances.clone(),
            speeds: grid.speeds.clone(),
            modes: self.cells.iter().map(|r| r.iter().map(|c| c.mode().mode).collect()).collect(),
            energy_pct: self.cells.iter().map(|r| r.iter().map(|c| c.mode().energy_pct().unwrap_or(100.0)).collect()).collect(),
        }
    }
}

/// A whole calibration.
#[derive(Clone, Debug, Serialize)]
pub struct Calibration {
    pub grid: Grid,
    pub target: Target,
    pub groups: Vec<GroupCalibration>,
}

impl Calibration {
    /// The scene's rules with the calibrated maps (replacing maps for the same objects).
    pub fn rules(&self, base: &Rules) -> Rules {
        let mut r = base.clone();
        r.maps.retain(|m| !m.objects.iter().any(|n| self.groups.iter().any(|g| g.objects.contains(n))));
        r.maps.extend(self.groups.iter().map(|g| g.map(&self.grid)));
        r
    }

    /// The cells whose picked mode does not meet the target: (group, row, column).
    pub fn unmet(&self) -> Vec<(usize, usize, usize)> {
        let mut v = Vec::new();
        for (g, gc) in self.groups.iter().enumerate() {
            for (r, row) in gc.cells.iter().enumerate() {
                for (c, cell) in row.iter().enumerate() {
                    if !cell.met() {
                        v.push((g, r, c));
                    }
                }
            }
        }
        v
    }
}

/// Whether two objects look the same to a calibration (everything but name, place and motion).
fn same_look(a: &Object, b: &Object) -> bool {
    let (ma, mb) = (&a.material, &b.material);
    let tex = match (&ma.texture, &mb.texture) {
        (None, None) => true,
        (Some((ta, sa)), Some((tb, sb))) => ta == tb && sa.unit == sb.unit && sa.filter == sb.filter && sa.wrap == sb.wrap,
        _ => false,
    };
    let cordic = match (&a.cordic, &b.cordic) {
        (None, None) => true,
        (Some((ia, na)), Some((ib, nb))) => ia.cordic().config() == ib.cordic().config() && na == nb,
        _ => false,
    };
    tex && cordic
        && (a.rotation, a.scale, a.shading, a.gouraud_specular, a.normals, a.pole_axis, a.cull_back, a.overrides) == (b.rotation, b.scale, b.shading, b.gouraud_specular, b.normals, b.pole_axis, b.cull_back, b.overrides)
        && (ma.color, ma.ka, ma.kd, ma.ks, ma.shininess, ma.uv_scale) == (mb.color, mb.ka, mb.kd, mb.ks, mb.shininess, mb.uv_scale)
        && (std::sync::Arc::ptr_eq(&a.mesh, &b.mesh) || a.mesh == b.mesh)
}

/// The scene's objects in groups that look the same (indices, in scene order).
pub fn groups(scene: &Scene) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::new();
    for (i, o) in scene.objects.iter().enumerate() {
        match out.iter_mut().find(|g| same_look(&scene.objects[g[0]], o)) {
            Some(g) => g.push(i),
            None => out.push(vec![i]),
        }
    }
    out
}

/// The mode a decision is, as a map cell writes it (its iterations those the object runs).
fn mode_of(adapted: &Object, d: &Decision) -> Mode {
    let shading = if d.gouraud {
        MapShading::Gouraud
    } else if d.fast_phong {
        MapShading::FastPhong
    } else {
        MapShading::Phong
    };
    Mode { shading, iters: cordic_iters_of(adapted), bilinear: d.bilinear && adapted.material.texture.is_some() }
}

/// The candidate decisions for an object (the rules' forcing applied), each with its mode and
/// the object in it; modes that draw the object the same way once (the first of them, so a
/// decision that leaves the object as it is reads `phong`), full quality first.
pub fn candidates(rules: &Rules, o: &Object) -> Vec<(Mode, Decision, Object)> {
    let mut out: Vec<(Mode, Decision, Object)> = Vec::new();
    for gouraud in [false, true] {
        for fast_phong in [false, true] {
            for &iters in &rules.iteration_modes() {
                for bilinear in [false, true] {
                    let d = rules.force(Decision { gouraud, fast_phong, cordic_iters: iters, bilinear }, &o.overrides);
                    let mut a = o.clone();
                    apply(&mut a, &d);
                    if out.iter().any(|(_, _, b)| modes_of(b) == modes_of(&a)) {
                        continue;
                    }
                    out.push((mode_of(&a, &d), d, a));
                }
            }
        }
    }
    out
}

/// The object alone in the scene at a cell: its bounding-box centre on the view axis at
/// `distance`, moving along the camera's right vector at `speed_px` pixels per frame.
pub fn cell_scene(scene: &Scene, o: &Object, distance: f64, speed_px: f64) -> Scene {
    let cam = &scene.camera;
    let fwd = (cam.look_at - cam.position).normalize();
    let right = fwd.cross(cam.up).normalize();
    let mut one = scene.clone();
    one.rules.spread_lights = false;
    // The cell's speed is the object's across a still camera.
    one.camera.velocity = DVec3::ZERO;
    let mut obj = o.clone();
    obj.angular_velocity = DVec3::ZERO;
    obj.velocity = DVec3::ZERO;
    obj.position = DVec3::ZERO;
    let (lo, hi) = obj.mesh.bounds();
    let offset = obj.model(0.0).transform_point3((lo + hi) * 0.5);
    obj.position = cam.position + fwd * distance - offset;
    let world_per_px = 2.0 * distance * (cam.fov_deg.to_radians() / 2.0).tan() / cam.height as f64;
    obj.velocity = right * speed_px * scene.animation.fps * world_per_px;
    one.objects = vec![obj];
    one
}

/// The bounding box of the pixels of any of `frames` that differ from `background`, or None.
fn region(frames: &[&Frame], background: [u8; 3]) -> Option<Rect> {
    let f0 = frames[0];
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    for f in frames {
        for (i, p) in f.rgb.iter().enumerate() {
            if *p != background {
                let (x, y) = (i as u32 % f0.width, i as u32 / f0.width);
                (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x + 1), y1.max(y + 1));
            }
        }
    }
    (x1 > x0).then_some(Rect { x0, y0, x1, y1 })
}

/// Measure every candidate of one object at one grid point (the pick is made by [`choose`]).
pub fn calibrate_cell(scene: &Scene, o: &Object, distance: f64, speed_px: f64, target: &Target) -> Cell {
    let one = cell_scene(scene, o, distance, speed_px);
    let placed = &one.objects[0];
    let reference = render_frame(&one, 0, &RenderOptions { reference: true, ..Default::default() });
    let energy_reference = scene.energy.energy(&reference_work(&reference.objects[0], placed)).total;
    let mut rendered = Vec::new();
    for (mode, d, _) in candidates(&scene.rules, placed) {
        let mut s = one.clone();
        apply(&mut s.objects[0], &d);
        let f = render_frame(&s, 0, &RenderOptions::default());
        let energy = scene.energy.energy(&work(&f.objects[0], &s.objects[0])).total;
        rendered.push((mode, f.frame, energy));
    }
    let background = to_frame(&[one.background], 1, 1).rgb[0];
    let mut all: Vec<&Frame> = vec![&reference.frame];
    all.extend(rendered.iter().map(|r| &r.1));
    let (w, h) = (scene.camera.width, scene.camera.height);
    let region = region(&all, background).map(|r| r.grown(5, w, h));
    let ppd = scene.viewing.pixels_per_degree(w);
    let velocity = degrees_per_second(speed_px, scene.animation.fps, ppd);
    let candidates: Vec<Measured> = rendered
        .iter()
        .map(|(mode, f, energy)| {
            let (psnr_db, ssim, visible_psnr_db) = match region {
                Some(r) => (f.psnr_in(&reference.frame, r), f.ssim_in(&reference.frame, r), visible_psnr(f, &reference.frame, r, ppd, velocity, &scene.rules.csf)),
                None => (f64::INFINITY, 1.0, f64::INFINITY),
            };
            Measured { mode: *mode, psnr_db, ssim, visible_psnr_db, energy: *energy, energy_reference, meets: target.met(psnr_db, ssim, visible_psnr_db) }
        })
        .collect();
    Cell { distance, speed_px, region, candidates, chosen: 0, met: false }
}

/// Pick each cell's mode: the least energy at the cell's point (ties: the better PSNR) among
/// the candidates that meet the target at the cell's point and at the grid points of its
/// other corners (the next distance, the next speed, both); else full quality, not met.
pub fn choose(cells: &mut [Vec<Cell>]) {
    let (nr, nc) = (cells.len(), cells.first().map_or(0, |r| r.len()));
    for r in 0..nr {
        for c in 0..nc {
            let corners: Vec<(usize, usize)> = [(r, c), (r + 1, c), (r, c + 1), (r + 1, c + 1)].into_iter().filter(|&(i, j)| i < nr && j < nc).collect();
            let ok = |k: usize| corners.iter().all(|&(i, j)| cells[i][j].candidates.get(k).is_some_and(|m| m.meets && m.mode == cells[r][c].candidates[k].mode));
            let here = &cells[r][c].candidates;
            let pick = (0..here.len()).filter(|&k| ok(k)).min_by(|&a, &b| here[a].energy.total_cmp(&here[b].energy).then(here[b].psnr_db.total_cmp(&here[a].psnr_db)));
            cells[r][c].chosen = pick.unwrap_or(0);
            cells[r][c].met = pick.is_some();
        }
    }
}

/// Calibrate every group of the scene's objects over the grid; `on_cell` is called after each
/// cell (for progress). Cells run in parallel.
pub fn calibrate(scene: &Scene, grid: &Grid, target: &Target, on_cell: &(dyn Fn() + Sync)) -> Calibration {
    let groups = groups(scene);
    let jobs: Vec<(usize, usize, usize)> = (0..groups.len()).flat_map(|g| (0..grid.distances.len()).flat_map(move |r| (0..grid.speeds.len()).map(move |c| (g, r, c)))).collect();
    let cells: Vec<Cell> = jobs
        .par_iter()
        .map(|&(g, r, c)| {
            let cell = calibrate_cell(scene, &scene.objects[groups[g][0]], grid.distances[r], grid.speeds[c], target);
            on_cell();
            cell
        })
        .collect();
    let mut it = cells.into_iter();
    let groups = groups
        .iter()
        .map(|g| {
            let mut cells: Vec<Vec<Cell>> = (0..grid.distances.len()).map(|_| (0..grid.speeds.len()).map(|_| it.next().unwrap()).collect()).collect();
            choose(&mut cells);
            GroupCalibration { objects: g.iter().map(|&i| scene.objects[i].name.clone()).collect(), cells }
        })
        .collect();
    Calibration { grid: grid.clone(), target: *target, groups }
}

/// The number of cells a calibration renders (for progress).
pub fn cell_count(scene: &Scene, grid: &Grid) -> usize {
    groups(scene).len() * grid.distances.len() * grid.speeds.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::adaptive::observe;
    use std::path::Path;

    const SCENE: &str = "[camera]\nposition = [0, 0, 6]\nlook_at = [0, 0, 0]\nfov = 45\nviewport = [96, 72]\n\n[animation]\nframes = 1\nfps = 30\nsubframes = 2\n\n[[light]]\nkind = \"directional\"\ndirection = [0.3, 0.8, 0.5]\n\n[[object]]\nname = \"a\"\nshape = \"sphere\"\nnormals = \"cordic\"\n[object.material]\nks = 0.5\nshininess = 20\n\n[[object]]\nname = \"b\"\nshape = \"sphere\"\nposition = [2, 0, -4]\nnormals = \"cordic\"\n[object.material]\nks = 0.5\nshininess = 20\n\n[[object]]\nname = \"c\"\nshape = \"cube\"\n[object.material]\nks = 0\n";

    #[test]
    fn a_cell_puts_the_object_on_the_view_axis_at_its_distance_and_speed() {
        let s = Scene::parse(SCENE, Path::new("s.toml")).unwrap();
        for (d, v) in [(5.0, 0.0), (12.0, 7.5)] {
            let one = cell_scene(&s, &s.objects[0], d, v);
            let obs = observe(&one, &one.objects[0], 0);
            // The speed is the surface's (the mean over the vertices), which perspective spreads
            // about the centre's by a little.
            assert!((obs.distance - d).abs() < 1e-9 && (obs.speed_px - v).abs() <= 0.01 * v, "{obs:?} at {d}, {v}");
        }
        assert_eq!(groups(&s), vec![vec![0, 1], vec![2]], "the two spheres look the same");
    }

    #[test]
    fn candidates_are_distinct_modes_with_full_quality_first() {
        let s = Scene::parse(SCENE, Path::new("s.toml")).unwrap();
        let c = candidates(&s.rules, &s.objects[0]);
        let modes: Vec<String> = c.iter().map(|m| m.0.to_string()).collect();
        assert_eq!(modes, ["phong@10", "phong@8", "phong@6", "fast-phong@10", "fast-phong@8", "fast-phong@6", "gouraud"]);
        // The cube is Phong without a specular term or CORDIC normals: Phong or Gouraud only.
        let cube: Vec<String> = candidates(&s.rules, &s.objects[2]).iter().map(|m| m.0.to_string()).collect();
        assert_eq!(cube, ["phong", "gouraud"]);
    }

    /// What a calibration expects a cell's mode to cost is what the render then measures: the
    /// object rendered adaptively at a cell's point, with the calibrated rules, costs the
    /// percentage of full quality that calibration measured for the mode it runs in, and the
    /// decision's expected figure (the map's) equals its measured one wherever the
    /// observation falls in that same cell.
    #[test]
    fn a_cell_costs_in_the_render_what_calibration_measured_for_it() {
        let s = Scene::parse(SCENE, Path::new("s.toml")).unwrap();
        let grid = Grid { distances: vec![4.0, 8.0], speeds: vec![0.0, 6.0] };
        let target = Target { min_psnr_db: Some(28.0), min_ssim: None, min_visible_psnr_db: None };
        let cal = calibrate(&s, &grid, &target, &|| {});
        let rules = cal.rules(&s.rules);
        let pct = |m: &Measured| m.energy_pct().expect("a full-quality frame that costs energy");
        let (mut same_cell, mut cheaper) = (0, 0);
        for (g, members) in groups(&s).iter().enumerate() {
            let o = &s.objects[members[0]];
            for (r, row) in cal.groups[g].cells.iter().enumerate() {
                for (c, cell) in row.iter().enumerate() {
                    let mut one = cell_scene(&s, o, cell.distance, cell.speed_px);
                    one.rules = rules.clone();
                    let f = crate::render::adaptive::render_adaptive(&one, 0);
                    let d = &f.decisions[0];
                    let measured = d.measured_energy_pct.expect("a measured energy");
                    assert!(cell.candidates.iter().any(|m| (pct(m) - measured).abs() < 1e-9), "{}: {measured}% is none of the calibrated modes' {:?}", o.name, cell.candidates.iter().map(pct).collect::<Vec<_>>());
                    if rules.map_for(&o.name).unwrap().cell(d.observation.distance, d.observation.speed_px) == Some((r, c)) {
                        let expected = d.expected_energy_pct.expect("the map's figure");
                        assert!((expected - measured).abs() < 1e-9 && (expected - pct(cell.mode())).abs() < 1e-9, "{}: expected {expected}%, measured {measured}%", o.name);
                        same_cell += 1;
                        cheaper += usize::from(measured < 100.0);
                    }
                }
            }
        }
        assert!(same_cell >= 4 && cheaper >= 1, "{same_cell} cells observed in place, {cheaper} of them cheaper than full quality");
    }
}
