//! The packages `agr generate all` writes into `hdl_out/`.

use golden::cordic::{AdderStyle, Cordic, CordicConfig, Preset};

use crate::rtl::cordic::{CordicRtl, Gating};
use crate::rtl::emit::Arch;
use crate::rtl::vinterp::VinterpRtl;
use golden::interp::{Interp, InterpConfig};
use crate::rtl::interface::Emitter;

/// The preset packages: paper pipelined and iterative (also with latch clock gating, the
/// ASIC variants the power report measures), accurate pipelined, accurate iterative with the
/// redundant adder.
pub fn preset_packages() -> Vec<CordicRtl> {
    let mk = |p: Preset, arch: Arch, adder: Option<AdderStyle>, gating: Gating| {
        let mut c = CordicConfig::preset(p);
        let mut name = CordicRtl::default_name(&Cordic::preset(p), arch, Some(p));
        if let Some(a) = adder {
            c.adder = a;
            name = format!("{name}_{}", a.name());
        }
        name.push_str(gating.name_suffix());
        CordicRtl::new(Cordic::new(c).expect("presets are valid"), arch, name).with_gating(gating)
    };
    vec![
        mk(Preset::Paper, Arch::Pipelined, None, Gating::None),
        mk(Preset::Paper, Arch::Iterative, None, Gating::None),
        mk(Preset::Paper, Arch::Pipelined, None, Gating::Latch),
        mk(Preset::Paper, Arch::Iterative, None, Gating::Latch),
        mk(Preset::Accurate, Arch::Pipelined, None, Gating::None),
        mk(Preset::Accurate, Arch::Iterative, Some(AdderStyle::Redundant), Gating::None),
    ]
}

/// The packages of hdl_out/ that `agr report power` measures by default.
pub const POWER_PRESETS: &[&str] = &[
    "cordic_paper_pipelined",
    "cordic_paper_iterative",
    "cordic_paper_pipelined_cg",
    "cordic_paper_iterative_cg",
    "cordic2d_cascade_paper",
    "texture_paper",
    "texture_paper_reduced",
];


/// The vector-interpolator presets: the paper's CORDIC pipelined and iterative, the accurate
/// one pipelined; 12-bit step counters.
pub fn preset_vinterp_packages() -> Vec<VinterpRtl> {
    [(Preset::Paper, Arch::Pipelined), (Preset::Paper, Arch::Iterative), (Preset::Accurate, Arch::Pipelined)]
        .into_iter()
        .map(|(p, arch)| {
            let interp = Interp::new(InterpConfig::for_cordic(CordicConfig::preset(p), VINTERP_PRESET_STEP_BITS)).expect("presets are valid");
            let name = VinterpRtl::default_name(&interp, arch, Some(p));
            VinterpRtl { interp, arch, name, interface: crate::rtl::interface::Interface::Ce, target: Default::default() }
        })
        .collect()
}

/// Step-counter bits of the vector-interpolator presets.
pub const VINTERP_PRESET_STEP_BITS: u32 = golden::interp::DEFAULT_STEP_BITS;


/// The texture-filter presets: the paper's unit without and with the MAC reductions, and
/// lerp8.
pub fn preset_texture_packages() -> Vec<crate::rtl::texture::TextureRtl> {
    golden::texture::TexturePreset::ALL
        .iter()
        .map(|&p| {
            let cfg = golden::texture::FilterConfig::preset(p);
            let name = crate::rtl::texture::TextureRtl::default_name(&cfg, Some(p));
            crate::rtl::texture::TextureRtl::new(golden::texture::FilterUnit::new(cfg).expect("presets are valid"), name)
        })
        .collect()
}

/// The 2D-CORDIC cascade presets, the baseline beside the 3D CORDIC presets: the paper's
/// widths and iterations, and faithful at 16 bits.
pub fn preset_cascade_packages() -> Vec<crate::rtl::cascade::CascadeRtl> {
    use crate::rtl::cascade::CascadeRtl;
    use golden::cascade::Cascade;
    [Preset::Paper, Preset::Accurate]
        .into_iter()
        .map(|p| {
            let core = Cascade::preset(p);
            let name = CascadeRtl::default_name(&core, Some(p));
            CascadeRtl::new(core, name)
        })
        .collect()
}

/// Every preset package `agr generate all` writes into `hdl_out/`: the CORDIC, cascade,
/// interpolator and texture presets, in that order.
pub fn all_presets() -> Vec<Box<dyn Emitter>> {
    let mut v: Vec<Box<dyn Emitter>> = Vec::new();
    v.extend(preset_packages().into_iter().map(|r| Box::new(r) as Box<dyn Emitter>));
    v.extend(preset_cascade_packages().into_iter().map(|r| Box::new(r) as Box<dyn Emitter>));
    v.extend(preset_vinterp_packages().into_iter().map(|r| Box::new(r) as Box<dyn Emitter>));
    v.extend(preset_texture_packages().into_iter().map(|r| Box::new(r) as Box<dyn Emitter>));
    v
}

/// The units `agr report unit-energy` measures for the adaptive renderer's energy model: the
/// paper's pipelined CORDIC (the anchor of the adder unit), and the paper's texture unit with
/// four channels (the two presets) and with one channel (the scenes' grey textures), without
/// reductions, with k = 0.05 alone, with N = 6 alone and with both.
pub fn unit_energy_packages() -> (CordicRtl, Vec<crate::rtl::texture::TextureRtl>) {
    use golden::texture::{FilterConfig, FilterUnit, TexturePreset};
    use crate::rtl::texture::TextureRtl;
    let paper = preset_packages().into_iter().next().expect("the paper pipelined preset comes first");
    // The renderer's normals come from the interpolator's CORDIC, which has no range handling
    // (its DDA keeps phi within +-pi/2): the unit measured is that core.
    let mut cfg = paper.core.config().clone();
    cfg.phi_range = golden::cordic::PhiRange::Unchecked;
    let cordic = CordicRtl::new(golden::cordic::Cordic::new(cfg).expect("valid"), paper.arch, format!("{}_unchecked", paper.name));
    let mut tex = preset_texture_packages();
    tex.retain(|t| t.unit.config().arith == golden::texture::Arith::Paper);
    let base = FilterConfig::preset(TexturePreset::Paper);
    let reduced = FilterConfig::preset(TexturePreset::PaperReduced);
    for (k, n) in [(0, 0), (reduced.weight_threshold, 0), (0, reduced.merge_msbs), (reduced.weight_threshold, reduced.merge_msbs)] {
        let cfg = FilterConfig { channels: 1, weight_threshold: k, merge_msbs: n, ..base.clone() };
        let name = TextureRtl::default_name(&cfg, None);
        tex.push(TextureRtl::new(FilterUnit::new(cfg).expect("valid"), name));
    }
    (cordic, tex)
}
