//! `agr report shading-power`: the paper's analytic model (Eq. 6-9), the Phong / Gouraud power
//! ratio of one equilateral triangle against its size, like Fig. 5, for the given unit costs
//! and for a range of multiplier-to-adder cost ratios.

use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use golden::shading_cost::{min_side, shading_power, UnitCosts};
use serde_json::json;

use crate::cli::plot::{draw, Panel, Series};
use crate::cli::table::{Format, Table};

#[derive(Args, Debug)]
pub struct ReportShadingPower {
    /// Normalized cost of an adder (and a subtracter).
    #[arg(long, default_value_t = 1.0)]
    pub adder_cost: f64,
    /// Normalized cost of a multiplier.
    #[arg(long, default_value_t = 1.5)]
    pub multiplier_cost: f64,
    /// Normalized cost of a divider.
    #[arg(long, default_value_t = 4.0)]
    pub divider_cost: f64,
    /// Multiplier costs of the extra curves of the plot (Fig. 5's family), comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = vec![1.0, 2.0, 3.0])]
    pub curves: Vec<f64>,
    /// Largest triangle side, pixels.
    #[arg(long, default_value_t = 30)]
    pub max_side: u32,
    #[arg(long, value_enum, default_value = "md")]
    pub format: Format,
    /// Draw the ratio against the side into FILE.png (or .svg).
    #[arg(long)]
    pub plot: Option<std::path::PathBuf>,
}

pub fn report(a: &ReportShadingPower) -> Result<ExitCode> {
    let u = UnitCosts { add: a.adder_cost, mul: a.multiplier_cost, div: a.divider_cost };
    u.validate()?;
    anyhow::ensure!(a.max_side >= 3, "invalid parameter `max-side`: {} is below 3 pixels", a.max_side);
    let sides: Vec<f64> = std::iter::once(min_side()).chain((3..=a.max_side).map(f64::from).filter(|&x| x > min_side())).collect();
    let rows: Vec<_> = sides.iter().map(|&x| shading_power(x, &u)).collect();
    match a.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&json!({"unit_costs": u, "rows": rows}))?),
        f => {
            let mut t = Table::new(&["side x (px)", "pixels p", "P_dda", "P_gouraud (Eq. 6)", "P_phong (Eq. 7)", "Phong / Gouraud (Eq. 9)"]);
            for r in &rows {
                t.push(vec![format!("{:.2}", r.side), format!("{:.2}", r.pixels), format!("{:.2}", r.dda), format!("{:.2}", r.gouraud), format!("{:.2}", r.phong), format!("{:.3}", r.ratio)]);
            }
            if f == Format::Csv {
                print!("{}", t.csv());
            } else {
                println!(
                    "Shading power of one equilateral triangle (paper section 3.1.1; adder {}, multiplier {}, divider {}; p = 0.43 x^2 + 0.13 x - 0.56, p >= 3)\n",
                    u.add, u.mul, u.div
                );
                print!("{}", t.md());
            }
        }
    }
    if let Some(path) = &a.plot {
        let mut series = vec![Series { label: format!("mul = {} (given)", u.mul), points: rows.iter().map(|r| (r.side, r.ratio)).collect(), markers_only: false }];
        for &m in &a.curves {
            let uc = UnitCosts { mul: m, ..u };
            uc.validate()?;
            series.push(Series { label: format!("mul = {m}"), points: sides.iter().map(|&x| (x, shading_power(x, &uc).ratio)).collect(), markers_only: false });
        }
        draw(path, &[Panel { title: "Phong / Gouraud power, one triangle (Fig. 5)".into(), x_label: "triangle side (pixels)".into(), y_label: "power ratio".into(), series, log_y: false }])?;
        eprintln!("agr: wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}
