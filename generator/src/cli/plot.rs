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
    let (w, h) = (720 * n.max(1) as u32, 540);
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

fn render<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("plotting: {e:?}"))?;
    let n = match fig {
        Figure::Curves(p) => p.len(),
        Figure::Maps(p) => p.len(),
    };
    let areas = root.split_evenly((1, n));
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
        let mut chart = ChartBuilder::on(area);
        chart.caption(&p.title, ("sans-serif", 20)).margin(12).x_label_area_size(40).y_label_area_size(60);
        let colors = [BLUE, RED, RGBColor(0, 140, 0), MAGENTA, RGBColor(0, 140, 160), BLACK];
        macro_rules! body {
            ($c:expr) => {{
                let mut c = $c;
                c.configure_mesh().x_desc(p.x_label.as_str()).y_desc(p.y_label.as_str()).draw().map_err(err)?;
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
                c.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(err)?;
            }};
        }
        if p.log_y {
            let (lo, hi) = (y0.max(1e-6) / 1.5, y1.max(1e-6) * 1.5);
            body!(chart.build_cartesian_2d(x0 - padx..x1 + padx, (lo..hi).log_scale()).map_err(err)?);
        } else {
            let pady = ((y1 - y0) * 0.08).max(1e-9);
            body!(chart.build_cartesian_2d(x0 - padx..x1 + padx, y0 - pady..y1 + pady).map_err(err)?);
        }
    }
    Ok(())
}
