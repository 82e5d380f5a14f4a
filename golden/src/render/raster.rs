//! Scan conversion as the paper's DDA does it: a triangle is split at its middle vertex, its
//! edges are walked one scanline at a time with per-line increments of x and of every
//! attribute, and each span is walked one pixel at a time with per-pixel increments
//! (Fig. 4's "DDA" block). Pixel centres are at (x + 0.5, y + 0.5); the top-left fill rule
//! decides the pixels on an edge: scanline y is drawn when its centre lies in
//! [y_top, y_bottom), pixel x when its centre lies in [x_left, x_right), so two triangles that
//! share an edge never both draw a pixel and leave no gap between them.
//!
//! Attributes are interpolated linearly in screen space (as the paper's shading hardware
//! does); a caller that needs perspective-correct values interpolates a / w and 1 / w.

/// A vertex on the screen: position in pixels (y down) and attributes.
#[derive(Clone, Debug, PartialEq)]
pub struct ScreenVertex {
    pub x: f64,
    pub y: f64,
    pub attrs: Vec<f64>,
}

/// What the DDA did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct DdaCounters {
    /// Scanlines with at least one pixel.
    pub spans: u64,
    /// Pixels produced.
    pub pixels: u64,
    /// Additions of the edge and span walks (one per attribute and x per line, one per
    /// attribute per pixel).
    pub additions: u64,
}

/// One span as the edge walk hands it to the span DDA: scanline, first pixel, pixel count,
/// attributes at the first pixel centre and their per-pixel increments.
#[derive(Clone, Debug, PartialEq)]
pub struct Span<'a> {
    pub y: u32,
    pub x0: u32,
    pub count: u32,
    pub start: &'a [f64],
    pub step: &'a [f64],
}

impl Span<'_> {
    /// Walk the span: `f(x, attrs)` for each pixel, attributes advanced by one addition each.
    pub fn walk(&self, mut f: impl FnMut(u32, &[f64])) {
        let mut a = self.start.to_vec();
        for k in 0..self.count {
            f(self.x0 + k, &a);
            for (v, d) in a.iter_mut().zip(self.step) {
                *v += d;
            }
        }
    }

    /// The attributes at pixel k of the span.
    pub fn at(&self, k: u32) -> Vec<f64> {
        self.start.iter().zip(self.step).map(|(s, d)| s + d * k as f64).collect()
    }
}

/// The scanlines `first..end` a triangle's walk covers (its pixel centres' rows, before any
/// clipping to a band or the frame), or None when it draws nothing (not finite, or no height).
/// A band `y_lo..y_hi` gets pixels from it only where the two ranges meet.
pub fn triangle_rows(v: [&ScreenVertex; 3]) -> Option<(i64, i64)> {
    sorted_rows(v).map(|(_, rows)| rows)
}

/// The vertices top to bottom and [`triangle_rows`]'s rows, or None when it draws nothing.
fn sorted_rows(v: [&ScreenVertex; 3]) -> Option<([&ScreenVertex; 3], (i64, i64))> {
    let mut p = v;
    p.sort_by(|a, b| a.y.total_cmp(&b.y));
    let [top, _, bot] = p;
    if !(bot.y > top.y) || p.iter().any(|q| !q.x.is_finite() || !q.y.is_finite()) {
        return None;
    }
    Some((p, ((top.y - 0.5).ceil() as i64, (bot.y - 0.5).ceil() as i64)))
}

/// Walk a triangle's edges; `span` is called for every scanline with pixels, top to bottom.
pub fn scan_triangle(v: [&ScreenVertex; 3], width: u32, height: u32, ctr: &mut DdaCounters, span: impl FnMut(&Span)) {
    scan_triangle_rows(v, width, 0, height, ctr, span)
}

/// [`scan_triangle`] restricted to the scanlines `y_lo..y_hi` (a band of the frame); the DDA
/// starts at the first of them, so every band produces exactly the pixels and attributes the
/// whole-frame walk does there.
pub fn scan_triangle_rows(v: [&ScreenVertex; 3], width: u32, y_lo: u32, y_hi: u32, ctr: &mut DdaCounters, mut span: impl FnMut(&Span)) {
    let Some(([top, mid, bot], (first, end))) = sorted_rows(v) else { return };
    let n = top.attrs.len();
    // Long edge top -> bot; the middle vertex is left or right of it.
    let t = (mid.y - top.y) / (bot.y - top.y);
    let long_x = top.x + (bot.x - top.x) * t;
    let mid_left = mid.x < long_x;
    let row_start = first.max(y_lo as i64);
    let row_end = end.min(y_hi as i64);
    if row_end <= row_start {
        return;
    }
    let mut attrs = vec![0.0; n];
    let mut step = vec![0.0; n];
    // An edge as a DDA: x and attributes at the first scanline centre, per-line increments.
    struct Edge {
        x: f64,
        dx: f64,
        a: Vec<f64>,
        da: Vec<f64>,
    }
    let edge = |s: &ScreenVertex, e: &ScreenVertex, y0: f64| -> Edge {
        let dy = e.y - s.y;
        let dx = (e.x - s.x) / dy;
        let da: Vec<f64> = (0..n).map(|k| (e.attrs[k] - s.attrs[k]) / dy).collect();
        let off = y0 - s.y;
        Edge { x: s.x + dx * off, dx, a: (0..n).map(|k| s.attrs[k] + da[k] * off).collect(), da }
    };
    let y0 = row_start as f64 + 0.5;
    let mut long = edge(top, bot, y0);
    let split = (mid.y - 0.5).ceil() as i64;
    let mut on_upper = mid.y > top.y && row_start < split;
    let mut short = if on_upper { edge(top, mid, y0) } else { edge(mid, bot, y0) };
    for y in row_start..row_end {
        if on_upper && y >= split {
            short = edge(mid, bot, y as f64 + 0.5);
            on_upper = false;
        }
        let (l, r) = if mid_left { (&short, &long) } else { (&long, &short) };
        let xs = ((l.x - 0.5).ceil().max(0.0)) as i64;
        let xe = ((r.x - 0.5).ceil().min(width as f64)) as i64;
        if xe > xs {
            let w = r.x - l.x;
            for k in 0..n {
                step[k] = if w > 0.0 { (r.a[k] - l.a[k]) / w } else { 0.0 };
                attrs[k] = l.a[k] + step[k] * (xs as f64 + 0.5 - l.x);
            }
            ctr.spans += 1;
            ctr.pixels += (xe - xs) as u64;
            ctr.additions += ((xe - xs) as u64) * n as u64;
            span(&Span { y: y as u32, x0: xs as u32, count: (xe - xs) as u32, start: &attrs, step: &step });
        }
        for e in [&mut long, &mut short] {
            e.x += e.dx;
            for k in 0..n {
                e.a[k] += e.da[k];
            }
        }
        ctr.additions += 2 * (n as u64 + 1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, a: f64) -> ScreenVertex {
        ScreenVertex { x, y, attrs: vec![a] }
    }

    /// A band gets spans from a triangle only where `triangle_rows` says their rows meet:
    /// triangles whose top and bottom sit on, just above and just below band edges (pixel
    /// centres at y + 0.5), thin ones, ones past the frame, and degenerate or non-finite ones.
    #[test]
    fn triangle_rows_say_which_bands_a_triangle_draws_in() {
        let ys = [-3.0, 0.0, 0.49, 0.5, 0.51, 7.5, 15.49, 15.5, 15.51, 16.0, 16.5, 31.5, 40.2, 47.5, 47.51, 60.0, f64::NAN];
        let mut tested = 0u32;
        for &y0 in &ys {
            for &y1 in &ys {
                let tri = [v(3.0, y0, 0.0), v(40.0, y1, 1.0), v(20.5, (y0 + y1) / 2.0 + 0.25, 2.0)];
                let rows = triangle_rows([&tri[0], &tri[1], &tri[2]]);
                for band in 0..3u32 {
                    let (lo, hi) = (16 * band, (16 * band + 16).min(48));
                    let mut n = 0;
                    scan_triangle_rows([&tri[0], &tri[1], &tri[2]], 64, lo, hi, &mut DdaCounters::default(), |_| n += 1);
                    let meet = rows.is_some_and(|(first, end)| first.max(lo as i64) < end.min(hi as i64));
                    // Rows that meet can still hold no pixel (a sliver between pixel centres),
                    // but rows that do not meet never give one.
                    assert!(meet || n == 0, "y {y0}, {y1}: band {band} drew {n} spans outside {rows:?}");
                    tested += n;
                }
            }
        }
        assert!(tested > 100, "the triangles drew {tested} spans in all");
        assert_eq!(triangle_rows([&v(0.0, 1.0, 0.0), &v(5.0, 1.0, 0.0), &v(2.0, 1.0, 0.0)]), None, "no height");
    }

    #[test]
    fn a_fan_of_triangles_covers_every_pixel_once() {
        // Triangles around a centre at odd positions (edges through pixel centres and not).
        let c = v(31.5, 24.0, 0.0);
        let ring: Vec<ScreenVertex> = (0..13)
            .map(|k| {
                let a = k as f64 / 13.0 * std::f64::consts::TAU;
                v(31.5 + 20.0 * a.cos(), 24.0 + 18.0 * a.sin(), 0.0)
            })
            .collect();
        let mut hits = vec![0u32; 64 * 48];
        let mut ctr = DdaCounters::default();
        for k in 0..13 {
            scan_triangle([&c, &ring[k], &ring[(k + 1) % 13]], 64, 48, &mut ctr, |s| s.walk(|x, _| hits[(s.y * 64 + x) as usize] += 1));
        }
        assert!(hits.iter().all(|&h| h <= 1), "a pixel drawn twice");
        // Every pixel centre strictly inside the polygon is drawn.
        let inside = |px: f64, py: f64| {
            (0..13).all(|k| {
                let (a, b) = (&ring[k], &ring[(k + 1) % 13]);
                (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x) > 1e-9
            })
        };
        let mut n = 0;
        for y in 0..48 {
            for x in 0..64 {
                if inside(x as f64 + 0.5, y as f64 + 0.5) {
                    assert_eq!(hits[y * 64 + x], 1, "gap at ({x}, {y})");
                    n += 1;
                }
            }
        }
        assert!(n > 800);
        assert_eq!(ctr.pixels, hits.iter().map(|&h| h as u64).sum::<u64>());
    }

    #[test]
    fn attributes_are_linear_and_exact_at_pixel_centres() {
        // a = x + 2 y over the triangle.
        let f = |x: f64, y: f64| x + 2.0 * y;
        let (a, b, c) = (v(2.0, 1.0, f(2.0, 1.0)), v(40.0, 7.0, f(40.0, 7.0)), v(11.0, 30.0, f(11.0, 30.0)));
        let mut ctr = DdaCounters::default();
        let mut worst: f64 = 0.0;
        scan_triangle([&a, &b, &c], 64, 48, &mut ctr, |s| s.walk(|x, at| worst = worst.max((at[0] - f(x as f64 + 0.5, s.y as f64 + 0.5)).abs())));
        assert!(worst < 1e-9, "{worst}");
        assert!(ctr.pixels > 300);
    }
}
