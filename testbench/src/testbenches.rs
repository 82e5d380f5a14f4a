//! Which testbench a package gets and the defines it takes, read from its `params.json`: the
//! clock-enable testbenches of the CORDIC, the cascade, the interpolator and the texture
//! filter, and the AXI4-Stream ones. One place decides them, for the runners and for the
//! package's `.core` file.

use anyhow::{bail, Context, Result};

use crate::params::Params;

/// Vectors one testbench run holds at most (its `$readmemh` memory depth).
pub const DEPTH: usize = 1 << 20;
/// The same for the texture testbench, whose vectors are about 360 bits wide.
pub const TEXTURE_DEPTH: usize = 1 << 16;

/// The memory depth of the testbench of a core (`cordic`, `vinterp`, `texture`): its memory is
/// `mem[0:depth]`, word 0 the count.
pub fn depth_of(core: &str) -> usize {
    if core == "texture" { TEXTURE_DEPTH } else { DEPTH }
}

/// The testbench of a core: file name, source, and the defines it takes, from the package's
/// `params.json` (one place decides them, for the runner and for the package's `.core` file).
pub struct Testbench {
    pub file_name: &'static str,
    pub source: &'static str,
    pub defines: Vec<(String, String)>,
    /// Vectors one run holds at most.
    pub depth: usize,
}

/// The testbench for a package described by its `params.json`; a rotation core with the range
/// flag `err` (`phi_range` fold or clamp; a package written before it has none) gets AGR_ERR.
pub fn testbench_for(params: &Params) -> Result<Testbench> {
    let mut tb = testbench_defines(params)?;
    if matches!(params.core.as_str(), "cordic" | "cascade") && params.config.get("phi_range").and_then(|v| v.as_str()).is_some_and(|r| r != "unchecked") {
        tb.defines.push(("AGR_ERR".into(), "1".into()));
    }
    Ok(tb)
}

fn testbench_defines(params: &Params) -> Result<Testbench> {
    let num = |path: &[&str]| params.config_num(path);
    let top = params.top.as_str();
    if params.interface.as_ref().and_then(|l| l.get("kind")).and_then(|v| v.as_str()) == Some("axis") {
        return axis_testbench(params);
    }
    match params.core.as_str() {
        "cordic" => {}
        "vinterp" => {
            let defines = vec![
                ("AGR_DUT".to_string(), top.to_string()),
                ("AGR_A".into(), num(&["cordic", "angle_bits"])?.to_string()),
                ("AGR_IB".into(), params.derived_num("iters_bits")?.to_string()),
                ("AGR_W".into(), num(&["cordic", "width"])?.to_string()),
                ("AGR_DTB".into(), params.derived_num("dtheta_bits")?.to_string()),
                ("AGR_DPB".into(), params.derived_num("dphi_bits")?.to_string()),
                ("AGR_S".into(), num(&["step_bits"])?.to_string()),
                ("AGR_LAT".into(), params.latency.to_string()),
                ("AGR_PER".into(), params.cycles_per_vector().to_string()),
                ("AGR_DEPTH".into(), DEPTH.to_string()),
            ];
            return Ok(Testbench { file_name: "tb_vinterp.v", source: crate::TB_VINTERP.as_str(), defines, depth: DEPTH });
        }
        "texture" => {
            let defines = vec![
                ("AGR_DUT".to_string(), top.to_string()),
                ("AGR_B".into(), num(&["texel_bits"])?.to_string()),
                ("AGR_C".into(), num(&["channels"])?.to_string()),
                ("AGR_F".into(), num(&["frac_bits"])?.to_string()),
                ("AGR_TW".into(), params.core_num("tag_bits")?.to_string()),
                ("AGR_LAT".into(), params.latency.to_string()),
                ("AGR_DEPTH".into(), TEXTURE_DEPTH.to_string()),
            ];
            return Ok(Testbench { file_name: "tb_texture.v", source: crate::TB_TEXTURE.as_str(), defines, depth: TEXTURE_DEPTH });
        }
        "cascade" => {
            let mut defines: Vec<(String, String)> = vec![
                ("AGR_DUT".to_string(), top.to_string()),
                ("AGR_A".into(), num(&["angle_bits"])?.to_string()),
                ("AGR_W".into(), num(&["width"])?.to_string()),
                ("AGR_DEPTH".into(), DEPTH.to_string()),
            ];
            // A cascade with runtime modes has an iters input, as the 3D CORDIC.
            let modes = params.config.get("modes").and_then(|m| m.as_array()).is_some_and(|m| !m.is_empty());
            defines.push(if modes { ("AGR_IB".into(), params.derived_num("iters_bits")?.to_string()) } else { ("AGR_NO_ITERS".into(), "1".into()) });
            defines.push(("AGR_LAT".into(), params.latency.to_string()));
            return Ok(Testbench { file_name: "tb_cordic.v", source: crate::TB_CORDIC.as_str(), defines, depth: DEPTH });
        }
        c => bail!("no testbench for core `{c}`"),
    }
    let mut defines = vec![
        ("AGR_DUT".to_string(), top.to_string()),
        ("AGR_A".into(), num(&["angle_bits"])?.to_string()),
        ("AGR_IB".into(), params.derived_num("iters_bits")?.to_string()),
        ("AGR_W".into(), num(&["width"])?.to_string()),
        ("AGR_DEPTH".into(), DEPTH.to_string()),
    ];
    match params.arch.as_str() {
        "pipelined" => defines.push(("AGR_LAT".into(), params.latency.to_string())),
        "iterative" => {
            defines.push(("AGR_ITERATIVE".into(), "1".into()));
            defines.push(("AGR_R".into(), num(&["rom_iterations"])?.to_string()));
            defines.push(("AGR_N".into(), num(&["iterations"])?.to_string()));
            // The cycles the front stages and the ROM read register add, to the latency and to
            // the interval: a mode's latency, iters - R + 2 + extra, less its iterations after
            // the ROM and the core's own two cycles (the ROM's edge and the resolve).
            let r = num(&["rom_iterations"])?;
            let extra = params
                .cycles
                .as_ref()
                .and_then(|c| c.latency_per_mode.iter().next())
                .and_then(|(m, &l)| (u64::from(l) + r).checked_sub(m.parse::<u64>().ok()? + 2))
                .context("params.json: no mode latency of iters - R + 2 cycles or more (`latency_per_mode`)")?;
            defines.push(("AGR_RR".into(), extra.to_string()));
        }
        a => bail!("unknown arch `{a}`"),
    }
    Ok(Testbench { file_name: "tb_cordic.v", source: crate::TB_CORDIC.as_str(), defines, depth: DEPTH })
}

/// The testbench of an AXI4-Stream wrapper (`params.json` `interface`): the field widths
/// from its layout, the wrapper's latency (params.json's, which counts the skid register).
fn axis_testbench(params: &Params) -> Result<Testbench> {
    let layout = params.interface.as_ref().context("params.json: no `interface`")?;
    let num = |p: &str| layout.pointer(p).and_then(|v| v.as_u64()).with_context(|| format!("params.json: no number at `interface{p}`"));
    let top = params.top.as_str();
    if params.core == "vinterp" {
        // The input fields in order: theta0, phi0, dtheta, dphi, steps.
        let f = |k: usize, what: &str| num(&format!("/s_axis_tdata/{k}/{what}"));
        let defines = vec![
            ("AGR_DUT".to_string(), top.to_string()),
            ("AGR_A".into(), f(0, "bits")?.to_string()),
            ("AGR_DTB".into(), f(2, "bits")?.to_string()),
            ("AGR_DPB".into(), f(3, "bits")?.to_string()),
            ("AGR_S".into(), f(4, "bits")?.to_string()),
            ("AGR_PH_L".into(), f(1, "lsb")?.to_string()),
            ("AGR_DT_L".into(), f(2, "lsb")?.to_string()),
            ("AGR_DP_L".into(), f(3, "lsb")?.to_string()),
            ("AGR_ST_L".into(), f(4, "lsb")?.to_string()),
            ("AGR_SB".into(), num("/s_axis_tdata_bits")?.to_string()),
            ("AGR_IB".into(), num("/s_axis_tuser_bits")?.to_string()),
            ("AGR_W".into(), num("/m_axis_tdata/0/bits")?.to_string()),
            ("AGR_WB".into(), (num("/m_axis_tdata_bits")? / 3).to_string()),
            ("AGR_LAT".into(), params.latency.to_string()),
            ("AGR_DEPTH".into(), DEPTH.to_string()),
        ];
        return Ok(Testbench { file_name: "tb_axis_vinterp.v", source: crate::TB_AXIS_VINTERP.as_str(), defines, depth: DEPTH });
    }
    if params.core == "texture" {
        // The input fields in order: texels_a, xf_a, yf_a, texels_b, xf_b, yf_b, lod_frac.
        let lsb = |k: usize| num(&format!("/s_axis_tdata/{k}/lsb"));
        let mut defines = vec![
            ("AGR_DUT".to_string(), top.to_string()),
            ("AGR_B".into(), params.config_num(&["texel_bits"])?.to_string()),
            ("AGR_C".into(), params.config_num(&["channels"])?.to_string()),
            ("AGR_F".into(), params.config_num(&["frac_bits"])?.to_string()),
            ("AGR_TW".into(), params.core_num("tag_bits")?.to_string()),
            ("AGR_LAT".into(), params.latency.to_string()),
            ("AGR_SB".into(), num("/s_axis_tdata_bits")?.to_string()),
            ("AGR_CBB".into(), num("/m_axis_tdata/1/lsb")?.to_string()),
            ("AGR_DEPTH".into(), TEXTURE_DEPTH.to_string()),
        ];
        for (k, d) in ["AGR_XA_L", "AGR_YA_L", "AGR_QB_L", "AGR_XB_L", "AGR_YB_L", "AGR_LF_L"].iter().enumerate() {
            defines.push((d.to_string(), lsb(k + 1)?.to_string()));
        }
        return Ok(Testbench { file_name: "tb_axis_texture.v", source: crate::TB_AXIS_TEXTURE.as_str(), defines, depth: TEXTURE_DEPTH });
    }
    let mut defines = vec![
        ("AGR_DUT".to_string(), top.to_string()),
        ("AGR_A".into(), num("/s_axis_tdata/0/bits")?.to_string()),
        ("AGR_AB".into(), (num("/s_axis_tdata_bits")? / 2).to_string()),
        ("AGR_W".into(), num("/m_axis_tdata/0/bits")?.to_string()),
        ("AGR_WB".into(), (num("/m_axis_tdata_bits")? / 3).to_string()),
        ("AGR_DEPTH".into(), DEPTH.to_string()),
    ];
    // s_axis_tuser: iters (if the core has runtime modes) and the user sideband above it;
    // m_axis_tuser: err (if the core has the range flag) and the user sideband above it.
    let field_bits = |stream: &str, name: &str| -> u64 {
        layout.get(stream).and_then(|f| f.as_array()).into_iter().flatten().filter(|f| f["name"] == name).filter_map(|f| f["bits"].as_u64()).sum()
    };
    match field_bits("s_axis_tuser", "iters") {
        0 => defines.push(("AGR_NO_ITERS".into(), "1".into())),
        ib => defines.push(("AGR_IB".into(), ib.to_string())),
    }
    let user = field_bits("s_axis_tuser", "user");
    anyhow::ensure!(user == field_bits("m_axis_tuser", "user"), "params.json: the user sideband differs between s_axis_tuser and m_axis_tuser");
    defines.push(("AGR_UB".into(), user.to_string()));
    // The optional ports, as params.json lists the top's.
    let ports = params.ports.as_ref().context("params.json: no `ports`")?;
    let (input, output) = (|p: &str| ports.inputs.contains_key(p), |p: &str| ports.outputs.contains_key(p));
    let tlast = input("s_axis_tlast");
    anyhow::ensure!(tlast == output("m_axis_tlast"), "params.json: TLAST on one stream only");
    for (on, define) in [
        (input("s_axis_tuser"), "AGR_S_TUSER"),
        (output("m_axis_tuser"), "AGR_M_TUSER"),
        (tlast, "AGR_TLAST"),
        (input("aclken"), "AGR_ACLKEN"),
        (!input("m_axis_tready"), "AGR_NB"),
        (!output("s_axis_tready"), "AGR_NO_S_READY"),
    ] {
        if on {
            defines.push((define.into(), "1".into()));
        }
    }
    let extra = num("/extra_latency")?;
    match params.arch.as_str() {
        "iterative" => {
            defines.push(("AGR_ITERATIVE".into(), "1".into()));
            defines.push(("AGR_LAT".into(), extra.to_string()));
        }
        // params.json's latency is the wrapper's (the core's and the skid register).
        _ => defines.push(("AGR_LAT".into(), params.latency.to_string())),
    }
    Ok(Testbench { file_name: "tb_axis.v", source: crate::TB_AXIS.as_str(), defines, depth: DEPTH })
}
