//! Plots of the reports with plotters, PNG or SVG by the file extension. Text is laid out with
//! a TrueType font found on the machine (DejaVu, Liberation, Lato) or `$AGR_FONT`.

use std::path::Path;

use anyhow::{bail, Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One curve: its label, its points, and whether to draw it as markers only.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub markers_only: bool,
}

/// One panel: axes and curves.
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub log_y: bool,
}

const FONT_PATHS: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/truetype/lato/Lato-Regular.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/Library/Fonts/Arial.ttf",
];

fn register_font() -> Result<()> {
    use std::sync::OnceLock;
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        let candidates: Vec<String> = std::env::var("AGR_FONT").into_iter().chain(FONT_PATHS.iter().map(|s| s.to_string())).collect();
        for p in &candidates {
            if let Ok(bytes) = std::fs::read(p) {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                return plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).map_err(|_| format!("{p}: not a usable TrueType font"));
            }
        }
        Err(format!("a plot needs a TrueType font: none of {} exists; set AGR_FONT=FILE.ttf (Debian: apt-get install fonts-dejavu-core)", candidates.join(", ")))
    })
    .clone()
    .map_err(|e| anyhow::anyhow!(e))
}

/// One map panel: a grid of labelled, coloured cells (a control map: the paper's Figs. 9 and
/// 17(b)), columns left to right, rows bottom to top.
pub struct MapPanel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub columns: Vec<String>,
    pub rows: Vec<String>,
    /// [row][column]: the text and the colour's index in the legend.
    pub cells: Vec<Vec<(String, usize)>>,
    /// The colours' names, by index.
    pub legend: Vec<String>,
}

/// What a plot file shows.
enum Figure<'a> {
    Curves(&'a [Panel]),
    Maps(&'a [MapPanel]),
}

/// Draw panels side by side into `path` (.png or .svg), written atomically.
pub fn draw(path: &Path, panels: &[Panel]) -> Result<()> {
    draw_figure(path, &Figure::Curves(panels), panels.len())
}

/// Draw map panels side by side into `path` (.png or .svg), written atomically.
pub fn draw_maps(path: &Path, panels: &[MapPanel]) -> Result<()> {
    draw_figure(path, &Figure::Maps(panels), panels.len())
}

fn draw_figure(path: &Path, fig: &Figure, n: usize) -> Result<()> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let (cols, rows) = grid(n);
    let (w, h) = (720 * cols as u32, 540 * rows as u32);
    // The temporary file keeps the extension (the PNG encoder goes by it).
    let stem = path.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{stem}.agr-tmp.{ext}"));
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    // A failed write leaves no partial temporary behind.
    let drawn = (|| -> Result<()> {
    match ext.as_str() {
        "png" => {
            register_font()?;
            let root = BitMapBackend::new(&tmp, (w, h)).into_drawing_area();
            render(&root, fig)?;
            root.present().map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
        }
        "svg" => {
            register_font()?;
            let root = SVGBackend::new(&tmp, (w, h)).into_drawing_area();
            render(&root, fig)?;
            root.present().map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
        }
        _ => bail!("invalid parameter `plot`: {} must end in .png or .svg", path.display()),
    }
    Ok(())
    })();
    if let Err(e) = drawn {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path).with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

/// The fill colours of map cells, by legend index.
const MAP_COLOURS: &[RGBColor] = &[
    RGBColor(198, 219, 239),
    RGBColor(161, 217, 155),
    RGBColor(253, 208, 162),
    RGBColor(218, 218, 235),
    RGBColor(252, 187, 161),
    RGBColor(199, 233, 192),
    RGBColor(254, 230, 206),
    RGBColor(188, 189, 220),
    RGBColor(255, 255, 178),
    RGBColor(204, 204, 204),
];

/// Panels per row and rows of a figure of `n` panels: side by side up to three, then rows of
/// three.
fn grid(n: usize) -> (usize, usize) {
    let cols = n.clamp(1, 3);
    (cols, n.max(1).div_ceil(cols))
}

fn render<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("plotting: {e:?}"))?;
    let n = match fig {
        Figure::Curves(p) => p.len(),
        Figure::Maps(p) => p.len(),
    };
    let (cols, rows) = grid(n);
    let areas = root.split_evenly((rows, cols));
    match fig {
        Figure::Curves(panels) => render_curves(&areas, panels),
        Figure::Maps(panels) => render_maps(&areas, panels),
    }
}

fn render_maps<DB: DrawingBackend>(areas: &[DrawingArea<DB, Shift>], panels: &[MapPanel]) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("plotting: {e:?}");
    for (area, p) in areas.iter().zip(panels) {
        let (nc, nr) = (p.columns.len().max(1) as i32, p.rows.len().max(1) as i32);
        let (cols, rows) = (p.columns.clone(), p.rows.clone());
        let (left, right) = area.split_horizontally(area.dim_in_pixel().0 * 7 / 10);
        let mut chart = ChartBuilder::on(&left)
            .caption(&p.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((0..nc - 1).into_segmented(), (0..nr - 1).into_segmented())
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(p.x_label.as_str())
            .y_desc(p.y_label.as_str())
            .x_labels(nc as usize)
            .y_labels(nr as usize)
            .x_label_formatter(&|v| match v {
                SegmentValue::CenterOf(i) => cols.get(*i as usize).cloned().unwrap_or_default(),
                _ => String::new(),
            })
            .y_label_formatter(&|v| match v {
                SegmentValue::CenterOf(i) => rows.get(*i as usize).cloned().unwrap_or_default(),
                _ => String::new(),
            })
            .draw()
            .map_err(err)?;
        let centred = TextStyle::from(("sans-serif", 13).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
        for (r, row) in p.cells.iter().enumerate() {
            for (c, (text, k)) in row.iter().enumerate() {
                let (c, r) = (c as i32, r as i32);
                let corners = [(SegmentValue::Exact(c), SegmentValue::Exact(r)), (SegmentValue::Exact(c + 1), SegmentValue::Exact(r + 1))];
                chart.draw_series(std::iter::once(Rectangle::new(corners.clone(), MAP_COLOURS[k % MAP_COLOURS.len()].filled()))).map_err(err)?;
                chart.draw_series(std::iter::once(Rectangle::new(corners, BLACK.mix(0.3).stroke_width(1)))).map_err(err)?;
                chart.draw_series(std::iter::once(Text::new(text.clone(), (SegmentValue::CenterOf(c), SegmentValue::CenterOf(r)), centred.clone()))).map_err(err)?;
            }
        }
        // The legend beside the map: one swatch per colour in use.
        let mut used: Vec<usize> = p.cells.iter().flatten().map(|c| c.1).collect();
        used.sort_unstable();
        used.dedup();
        let font = ("sans-serif", 13).into_font();
        for (j, &k) in used.iter().enumerate() {
            let y = 60 + 24 * j as i32;
            right.draw(&Rectangle::new([(4, y), (20, y + 16)], MAP_COLOURS[k % MAP_COLOURS.len()].filled())).map_err(err)?;
            right.draw(&Rectangle::new([(4, y), (20, y + 16)], BLACK.mix(0.5).stroke_width(1))).map_err(err)?;
            right.draw(&Text::new(p.legend.get(k).cloned().unwrap_or_default(), (26, y + 2), font.clone())).map_err(err)?;
        }
    }
    Ok(())
}

fn render_curves<DB: DrawingBackend>(areas: &[DrawingArea<DB, Shift>], panels: &[Panel]) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("plotting: {e:?}");
    for (area, p) in areas.iter().zip(panels) {
        let pts = p.series.iter().flat_map(|s| s.points.iter().copied());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for (x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        let padx = ((x1 - x0) * 0.05).max(0.5);
        let (xlo, xhi) = (x0 - padx, x1 + padx);
        let (ylo, yhi) = if p.log_y { (y0.max(1e-6) / 1.5, y1.max(1e-6) * 1.5) } else { let pady = ((y1 - y0) * 0.08).max(1e-9); (y0 - pady, y1 + pady) };
        // Whole-number x values (cycles, iterations) get whole-number ticks only.
        let whole = p.series.iter().flat_map(|s| s.points.iter()).all(|&(x, _)| x == x.round());
        let x_ticks = if whole { ((xhi.floor() - xlo.ceil()) as usize + 1).clamp(2, 11) } else { 10 };
        // Log axes: ticks at 1, 2 and 5 times the powers of ten (no minor lines, no two ticks
        // that print alike).
        let y_keys: Vec<f64> = if p.log_y {
            let mut v = Vec::new();
            let mut d = 10f64.powi(ylo.log10().floor() as i32);
            while d <= yhi {
                for m in [1.0, 2.0, 5.0] {
                    if (ylo..=yhi).contains(&(m * d)) {
                        v.push(m * d);
                    }
                }
                d *= 10.0;
            }
            v
        } else {
            Vec::new()
        };
        let legend_at = legend_corner(p, (xlo, xhi), (ylo, yhi));
        let mut chart = ChartBuilder::on(area);
        chart.caption(&p.title, ("sans-serif", 20)).margin(12).x_label_area_size(40).y_label_area_size(60);
        let colors = [BLUE, RED, RGBColor(0, 140, 0), MAGENTA, RGBColor(0, 140, 160), BLACK];
        macro_rules! body {
            ($c:expr) => {{
                let mut c = $c;
                c.configure_mesh()
                    .x_desc(p.x_label.as_str())
                    .y_desc(p.y_label.as_str())
                    .max_light_lines(2)
                    .x_labels(x_ticks)
                    .x_label_formatter(&|v| if whole && *v != v.round() { String::new() } else { tick(*v) })
                    .y_label_formatter(&|v| tick(*v))
                    .draw()
                    .map_err(err)?;
                for (k, s) in p.series.iter().enumerate() {
                    let col = colors[k % colors.len()];
                    if s.markers_only {
                        c.draw_series(s.points.iter().map(|&(x, y)| Circle::new((x, y), 6, col.stroke_width(2))))
                            .map_err(err)?
                            .label(s.label.as_str())
                            .legend(move |(x, y)| Circle::new((x + 10, y), 5, col.stroke_width(2)));
                    } else {
                        c.draw_series(LineSeries::new(s.points.iter().copied(), col.stroke_width(2)))
                            .map_err(err)?
                            .label(s.label.as_str())
                            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
                        c.draw_series(s.points.iter().map(|&(x, y)| Circle::new((x, y), 3, col.filled()))).map_err(err)?;
                    }
                }
                c.configure_series_labels().position(legend_at).background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(err)?;
            }};
        }
        if p.log_y {
            body!(chart.build_cartesian_2d(xlo..xhi, (ylo..yhi).log_scale().with_key_points(y_keys)).map_err(err)?);
        } else {
            body!(chart.build_cartesian_2d(xlo..xhi, ylo..yhi).map_err(err)?);
        }
    }
    Ok(())
}

/// A tick label: whole numbers without a fraction, others with at most three significant
/// digits and no trailing zeros.
fn tick(v: f64) -> String {
    if v == v.round() && v.abs() < 1e9 {
        return format!("{v:.0}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.digits$}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The corner of a panel where the legend covers the fewest data points: each corner's box
/// (40% of the width, 8% of the height per series and 5% more) is counted, upper corners
/// first on a tie.
fn legend_corner(p: &Panel, x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    let fy = |v: f64| if p.log_y { v.max(1e-12).log10() } else { v };
    let (ylo, yhi) = (fy(y.0), fy(y.1));
    let (bw, bh) = (0.4 * (x.1 - x.0), (0.08 * p.series.len() as f64 + 0.05) * (yhi - ylo));
    let boxes = [
        (SeriesLabelPosition::UpperRight, x.1 - bw, x.1, yhi - bh, yhi),
        (SeriesLabelPosition::UpperLeft, x.0, x.0 + bw, yhi - bh, yhi),
        (SeriesLabelPosition::LowerRight, x.1 - bw, x.1, ylo, ylo + bh),
        (SeriesLabelPosition::LowerLeft, x.0, x.0 + bw, ylo, ylo + bh),
    ];
    // The curves between their points count too: sample each segment.
    let mut pts = Vec::new();
    for s in &p.series {
        pts.extend(s.points.iter().map(|&(a, b)| (a, fy(b))));
        if !s.markers_only {
            for w in s.points.windows(2) {
                for k in 1..8 {
                    let t = k as f64 / 8.0;
                    pts.push((w[0].0 + t * (w[1].0 - w[0].0), fy(w[0].1) + t * (fy(w[1].1) - fy(w[0].1))));
                }
            }
        }
    }
    let covered = |b: &(SeriesLabelPosition, f64, f64, f64, f64)| pts.iter().filter(|&&(px, py)| px >= b.1 && px <= b.2 && py >= b.3 && py <= b.4).count();
    let best = boxes.iter().min_by_key(|b| covered(b)).map(|b| b.0.clone());
    best.unwrap_or(SeriesLabelPosition::UpperRight)
}

/// Height of the label strip over a sheet's panels and of the colour-scale strip under them.
pub const SHEET_LABEL_PX: u32 = 4 + SHEET_LABEL_LINES * SHEET_LINE_PX;

/// Lines of a sheet's panel label (a longer one wraps onto them).
const SHEET_LABEL_LINES: u32 = 2;

/// The height of one line of a label.
const SHEET_LINE_PX: u32 = 14;

/// `text` wrapped at spaces into lines of at most `fit` characters, at most `lines` of them
/// (the last cut with an ellipsis if the text goes on).
fn wrap(text: &str, fit: usize, lines: usize) -> Vec<String> {
    let mut out: Vec<String> = vec![String::new()];
    for word in text.split(' ') {
        let cur = out.last_mut().expect("a line");
        if cur.is_empty() || cur.chars().count() + 1 + word.chars().count() <= fit {
            if !cur.is_empty() {
                cur.push(' ');
            }
            cur.push_str(word);
        } else {
            out.push(word.to_string());
        }
    }
    if out.len() > lines {
        out.truncate(lines);
        let last = out.last_mut().expect("a line");
        last.push_str(" …");
    }
    out.into_iter().map(|l| if l.chars().count() > fit { l.chars().take(fit.saturating_sub(1)).chain(std::iter::once('…')).collect() } else { l }).collect()
}
pub const SHEET_SCALE_PX: u32 = 22;

/// A reference / approximation / difference sheet (three panels side by side, as
/// `golden::render::renderer::sheet` lays them out) with `labels` over the panels and, under
/// the difference panel, the colour scale of the amplified difference: black where the frames
/// agree, white from 255 / `gain` levels of difference up (per channel, 8-bit).
pub fn labelled_sheet(sheet: &golden::render::Frame, labels: [&str; 3], gain: f64) -> Result<golden::render::Frame> {
    labelled_sheet_with_notes(sheet, labels, gain, &[])
}

/// Height of one line of a sheet's notes, pixels.
const SHEET_NOTE_PX: u32 = 12;

/// [`labelled_sheet`] with notes under the scale, the sheet's whole width each, wrapped (the
/// adaptive sheet's: each object's decision and why).
pub fn labelled_sheet_with_notes(sheet: &golden::render::Frame, labels: [&str; 3], gain: f64, notes: &[String]) -> Result<golden::render::Frame> {
    register_font().map_err(|e| anyhow::anyhow!("{e}"))?;
    let (w, h) = (sheet.width, sheet.height);
    let panel = w / 3;
    // About 5.5 px per character at 10 px.
    let note_fit = (w as usize).saturating_sub(6) / 6;
    let note_lines: Vec<String> = notes.iter().flat_map(|n| wrap(n, note_fit, usize::MAX)).collect();
    let notes_px = if note_lines.is_empty() { 0 } else { 4 + note_lines.len() as u32 * SHEET_NOTE_PX };
    let total = h + SHEET_LABEL_PX + SHEET_SCALE_PX + notes_px;
    let mut buf = vec![255u8; (w * total * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, total)).into_drawing_area();
        let err = |e: plotters::drawing::DrawingAreaErrorKind<_>| anyhow::anyhow!("drawing the sheet: {e:?}");
        root.fill(&WHITE).map_err(err)?;
        let font = ("sans-serif", 12).into_font().color(&BLACK);
        for (k, l) in labels.iter().enumerate() {
            // Wrap a label that does not fit its panel's width (about 6.5 px per character).
            let fit = (panel as usize).saturating_sub(6) / 7;
            for (n, line) in wrap(l, fit, SHEET_LABEL_LINES as usize).into_iter().enumerate() {
                root.draw(&Text::new(line, (k as i32 * panel as i32 + 3, 3 + n as i32 * SHEET_LINE_PX as i32), font.clone())).map_err(err)?;
            }
        }
        // The scale: a grey ramp from 0 to 255 / gain levels over the difference panel.
        let (x0, x1) = (2 * panel as i32 + 4, 3 * panel as i32 - 4);
        let y0 = (SHEET_LABEL_PX + h) as i32 + 3;
        let span = (x1 - x0).max(1);
        for x in x0..x1 {
            let v = (255 * (x - x0) / span) as u8;
            root.draw(&Rectangle::new([(x, y0), (x + 1, y0 + 6)], RGBColor(v, v, v).filled())).map_err(err)?;
        }
        let small = ("sans-serif", 10).into_font().color(&BLACK);
        root.draw(&Text::new("0".to_string(), (x0, y0 + 7), small.clone())).map_err(err)?;
        let top = format!("{} levels (x{})", super::table::num(255.0 / gain, 1), super::table::given(gain));
        let right = TextStyle::from(small).pos(Pos::new(HPos::Right, VPos::Top));
        root.draw(&Text::new(top, (x1, y0 + 7), right)).map_err(err)?;
        let note_font = ("sans-serif", 10).into_font().color(&BLACK);
        let n0 = (SHEET_LABEL_PX + h + SHEET_SCALE_PX) as i32 + 2;
        for (n, line) in note_lines.iter().enumerate() {
            root.draw(&Text::new(line.clone(), (3, n0 + n as i32 * SHEET_NOTE_PX as i32), note_font.clone())).map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    let mut rgb = Vec::with_capacity((w * total) as usize);
    for p in buf.chunks_exact(3) {
        rgb.push([p[0], p[1], p[2]]);
    }
    // The panels themselves, exactly as they were.
    for y in 0..h {
        for x in 0..w {
            rgb[((y + SHEET_LABEL_PX) * w + x) as usize] = sheet.rgb[(y * w + x) as usize];
        }
    }
    Ok(golden::render::Frame { width: w, height: total, rgb })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_label_wraps_at_spaces_and_keeps_every_word_that_fits() {
        let caption = "adaptive: gouraud, fast-phong, PSNR 37.50 dB, 24.2% energy saved";
        let lines = wrap(caption, 40, 2);
        assert_eq!(lines.join(" "), caption);
        assert!(lines.iter().all(|l| l.chars().count() <= 40), "{lines:?}");
        let long = wrap(&"word ".repeat(40), 20, 2);
        assert_eq!(long.len(), 2);
        assert!(long[1].ends_with('…'), "{long:?}");
    }

    #[test]
    fn ticks_print_whole_numbers_without_a_fraction_and_no_trailing_zeros() {
        assert_eq!([1.0, 10.0, 2.5, 0.125, 0.5, 1234.0, 0.3333333].map(tick), ["1", "10", "2.5", "0.125", "0.5", "1234", "0.333"]);
    }

    fn curve(points: Vec<(f64, f64)>) -> Series {
        Series { label: "c".into(), points, markers_only: false }
    }

    /// Curves that rise to the right (Fig. 5) leave the upper left corner free; falling ones
    /// (error against cycles) the upper right; the legend goes there.
    #[test]
    fn the_legend_goes_to_the_emptiest_corner() {
        let rising = Panel { title: String::new(), x_label: String::new(), y_label: String::new(), series: (1..5).map(|k| curve((0..30).map(|x| (x as f64, k as f64 * (x as f64).sqrt())).collect())).collect(), log_y: false };
        assert!(matches!(legend_corner(&rising, (0.0, 29.0), (0.0, 22.0)), SeriesLabelPosition::UpperLeft));
        let falling = Panel { series: vec![curve(vec![(1.0, 32.0), (2.0, 16.0), (4.0, 5.0), (6.0, 2.5)])], log_y: true, ..rising };
        assert!(matches!(legend_corner(&falling, (0.5, 6.5), (0.4, 48.0)), SeriesLabelPosition::UpperRight | SeriesLabelPosition::LowerLeft));
        assert!(!matches!(legend_corner(&falling, (0.5, 6.5), (0.4, 48.0)), SeriesLabelPosition::UpperLeft));
    }
}
