//! The matrix of `agr verify --all`: the presets, then grids of every core from the smallest
//! width to the largest ([`full_matrix`]).

use std::path::Path;

use anyhow::Result;
use golden::cordic::{AdderStyle, Cordic, CordicParams, RotationParams};
use testbench::vectors::cascade as vec_cascade;
use testbench::vectors::cordic as vec_cordic;

use crate::rtl::cascade::CascadeRtl;
use crate::rtl::cordic::{CordicRtl, Gating, Pipelining, Resolve, Target};
use crate::rtl::emit::Arch;
use super::job::*;
use crate::rtl::presets::{preset_cascade_packages, preset_packages, preset_texture_packages, preset_vinterp_packages};
use crate::rtl::texture::TextureRtl;
use crate::rtl::vinterp::VinterpRtl;

/// The full matrix of `agr verify --all`: the presets, then a grid; the texture-filter jobs
/// sample `tex`.
pub fn full_matrix(tex: &Path) -> Result<Vec<(Job, bool)>> {
    let mut out = Vec::new();
    let random = |count| VectorPlan { count, exhaustive: false, seed: 1, shard: None };
    for rtl in preset_packages() {
        let exhaustive = vec_cordic::exhaustive_count(&rtl.core) <= 1 << 26;
        if rtl.arch == Arch::Pipelined && rtl.gating == Gating::None {
            // The same preset resolved at the output stage (the smaller core).
            let ro = rtl.clone().with_resolve(Resolve::Output);
            let ro = CordicRtl { name: format!("{}{}", ro.name, Resolve::Output.name_suffix()), ..ro };
            out.push((Job::Cordic(ro, VectorPlan { exhaustive, ..random(1_000_000) }), true));
        }
        if rtl.arch == Arch::Pipelined {
            // The same preset with its angle recoding in stages of one and two steps, with two
            // steps and the ROM read register, and with two stages per iteration (every
            // register of the fastest pipeline; and alone, resolved at the output); gated: the
            // fastest pipeline.
            let variants: &[(u32, bool, u32, Resolve)] = if rtl.gating == Gating::None {
                &[(1, false, 1, Resolve::Early), (2, false, 1, Resolve::Early), (2, true, 1, Resolve::Early), (1, true, 2, Resolve::Early), (0, false, 2, Resolve::Output)]
            } else {
                &[(1, true, 2, Resolve::Early)]
            };
            for &(front_steps, rom_register, iteration_stages, resolve) in variants {
                let pipe = Pipelining { front_steps, rom_register, iteration_stages, ..Pipelining::default() };
                let v = rtl.clone().with_pipelining(pipe).with_resolve(resolve);
                let name = format!("{}{}{}", rtl.name.strip_suffix(rtl.gating.name_suffix()).unwrap_or(&rtl.name), resolve.name_suffix(), pipe.suffix()) + rtl.gating.name_suffix();
                out.push((Job::Cordic(CordicRtl { name, ..v }, VectorPlan { exhaustive, ..random(1_000_000) }), false));
            }
            if rtl.gating == Gating::None {
                // The preset's widths and iterations as an FPGA core: the tree adder (carry
                // chains), resolved at the output, every pipeline register and the control
                // copies (the fastest clock of these widths on ECP5; README, ECP5).
                let core = Cordic::new(golden::cordic::CordicConfig { adder: AdderStyle::Tree, ..rtl.core.config().clone() })?;
                let pipe = Pipelining { front_steps: 1, rom_register: true, iteration_stages: 2, control_copies: true, ..Pipelining::default() };
                let name = format!("{}{}{}", CordicRtl::default_name(&core, rtl.arch, None), Resolve::Output.name_suffix(), pipe.suffix());
                let v = CordicRtl::new(core, rtl.arch, name).with_pipelining(pipe).with_resolve(Resolve::Output);
                out.push((Job::Cordic(v, VectorPlan { exhaustive, ..random(1_000_000) }), false));
            }
        }
        if rtl.arch == Arch::Iterative && rtl.gating == Gating::None {
            // The iterative preset with its ROM read register (the ROM in block RAM).
            let pipe = Pipelining { rom_register: true, ..Pipelining::default() };
            let name = format!("{}{}", rtl.name, pipe.suffix());
            out.push((Job::Cordic(CordicRtl { name, ..rtl.clone().with_pipelining(pipe) }, VectorPlan { exhaustive, ..random(1_000_000) }), false));
        }
        if rtl.gating == Gating::None {
            // The ROM in ECP5 block RAM (DP16KD primitives and their model), alone and, for
            // the pipelined core, with the recoding in stages of one step.
            let fronts: &[u32] = if rtl.arch == Arch::Pipelined { &[0, 1] } else { &[0] };
            for &front_steps in fronts {
                let pipe = Pipelining { front_steps, target: Target::Ecp5, ..Pipelining::default() };
                let name = format!("{}{}", rtl.name, pipe.suffix());
                out.push((Job::Cordic(CordicRtl { name, ..rtl.clone().with_pipelining(pipe) }, VectorPlan { exhaustive, ..random(1_000_000) }), false));
            }
        }
        if rtl.gating == Gating::None {
            // Behind the AXI4-Stream wrapper (random valid and ready on both streams).
            let axis = crate::rtl::interface::Interface::Axis;
            let name = format!("{}{}", rtl.name, axis.name_suffix());
            out.push((Job::Cordic(CordicRtl { name, ..rtl.clone().with_interface(axis) }, random(200_000)), false));
            // Non-blocking, with aclken, TLAST and user bits (random aclken too).
            let opts = full_stream_options();
            let name = format!("{}{}{}", rtl.name, axis.name_suffix(), opts.name_suffix());
            out.push((Job::Cordic(CordicRtl { name, ..rtl.clone().with_interface(axis).with_axis(opts) }, random(200_000)), false));
        }
        out.push((Job::Cordic(rtl, VectorPlan { exhaustive, ..random(1_000_000) }), true));
    }
    for rtl in preset_cascade_packages() {
        let exhaustive = vec_cascade::exhaustive_count(&rtl.core) <= 1 << 26;
        let axis = crate::rtl::interface::Interface::Axis;
        let name = format!("{}{}", rtl.name, axis.name_suffix());
        out.push((Job::Cascade(CascadeRtl { name, interface: axis, ..rtl.clone() }, random(200_000)), false));
        let opts = full_stream_options();
        let name = format!("{}{}{}", rtl.name, axis.name_suffix(), opts.name_suffix());
        out.push((Job::Cascade(CascadeRtl { name, interface: axis, axis: opts, ..rtl.clone() }, random(200_000)), false));
        out.push((Job::Cascade(rtl, VectorPlan { exhaustive, ..random(1_000_000) }), true));
    }
    for rtl in cascade_grid()? {
        let exhaustive = vec_cascade::exhaustive_count(&rtl.core) <= 1 << 22;
        out.push((Job::Cascade(rtl, VectorPlan { exhaustive, ..random(200_000) }), false));
    }
    for rtl in preset_vinterp_packages() {
        // Behind the AXI4-Stream wrapper (a span per input beat, m_axis_tlast on its last vector).
        let axis = crate::rtl::interface::Interface::Axis;
        let name = format!("{}{}", rtl.name, axis.name_suffix());
        out.push((Job::Vinterp(VinterpRtl { name, interface: axis, ..rtl.clone() }, random(500)), false));
        // The CORDIC's ROM in ECP5 block RAM.
        let name = format!("{}{}", rtl.name, Target::Ecp5.name_suffix());
        out.push((Job::Vinterp(VinterpRtl { name, target: Target::Ecp5, ..rtl.clone() }, random(500)), false));
        out.push((Job::Vinterp(rtl, random(2000)), true));
    }
    let tex = tex.to_path_buf();
    for rtl in preset_texture_packages() {
        // Behind the AXI4-Stream wrapper (aclk unrelated to the filter's clocks, random valid
        // and ready).
        let axis = crate::rtl::interface::Interface::Axis;
        let name = format!("{}{}", rtl.name, axis.name_suffix());
        out.push((Job::Texture(TextureRtl { name, interface: axis, ..rtl.clone() }, random(20_000), tex.clone()), false));
        let deep = crate::rtl::texture::TexturePipeline::Deep;
        let name = format!("{}{}", rtl.name, deep.name_suffix());
        out.push((Job::Texture(TextureRtl { name, pipeline: deep, ..rtl.clone() }, random(20_000), tex.clone()), false));
        out.push((Job::Texture(rtl, random(50_000), tex.clone()), true));
    }
    for rtl in texture_grid()? {
        out.push((Job::Texture(rtl, random(20_000), tex.clone()), false));
    }
    for w in [4u32, 6, 8, 10, 12, 16, 20, 24] {
        for r in [0u32, 2, 5] {
            for adder in AdderStyle::ALL.iter().copied() {
                let (cfg, _) = CordicParams { rotation: RotationParams { width: Some(w), ..Default::default() }, rom_iterations: Some(r), adder: Some(adder), ..Default::default() }.resolve()?;
                let core = Cordic::new(cfg)?;
                for &arch in Arch::ALL {
                    let exhaustive = vec_cordic::exhaustive_count(&core) <= 1 << 22;
                    let name = CordicRtl::default_name(&core, arch, None);
                    out.push((Job::Cordic(CordicRtl::new(core.clone(), arch, name), VectorPlan { exhaustive, ..random(200_000) }), false));
                }
            }
        }
    }
    Ok(out)
}

/// The cascade grid of `verify --all`: faithful cascades from the smallest width to 28 bits,
/// both shift roundings, the widest (32 bits, not faithful), and one- and two-iteration corners;
/// then runtime modes at the paper preset, those corners, 16 bits and the widest.
pub fn cascade_grid() -> Result<Vec<CascadeRtl>> {
    use golden::cascade::{Cascade, CascadeParams};
    use golden::cordic::{RotationParams, ShiftRounding};
    let mut out = Vec::new();
    let mut push = |p: RotationParams, modes: Option<Vec<u32>>| -> Result<()> {
        let (cfg, _) = CascadeParams { rotation: p, modes }.resolve()?;
        let core = Cascade::new(cfg)?;
        let name = CascadeRtl::default_name(&core, None);
        out.push(CascadeRtl::new(core, name));
        Ok(())
    };
    for w in [4u32, 8, 12, 16, 24, 28] {
        for sr in [ShiftRounding::Truncate, ShiftRounding::HalfUp] {
            push(RotationParams { width: Some(w), shift_rounding: Some(sr), ..Default::default() }, None)?;
        }
    }
    // The widest: no faithful cascade exists at 32 bits (it would need more angle bits).
    push(RotationParams { width: Some(32), iterations: Some(33), guard_bits: Some(6), angle_bits: Some(32), ..Default::default() }, None)?;
    push(RotationParams { width: Some(6), iterations: Some(1), guard_bits: Some(0), angle_bits: Some(6), ..Default::default() }, None)?;
    push(RotationParams { width: Some(8), iterations: Some(2), guard_bits: Some(1), angle_bits: Some(8), angle_guard_bits: Some(0), ..Default::default() }, None)?;
    // Runtime modes: the paper's, at the one- and two-iteration corners and the widest.
    push(RotationParams { preset: Some(golden::cordic::Preset::Paper), ..Default::default() }, None)?;
    push(RotationParams { width: Some(6), iterations: Some(1), guard_bits: Some(0), angle_bits: Some(6), ..Default::default() }, Some(vec![1]))?;
    push(RotationParams { width: Some(8), iterations: Some(2), guard_bits: Some(1), angle_bits: Some(8), angle_guard_bits: Some(0), ..Default::default() }, Some(vec![1, 2]))?;
    push(RotationParams { width: Some(16), ..Default::default() }, Some(vec![4, 10, 18]))?;
    push(RotationParams { width: Some(32), iterations: Some(33), guard_bits: Some(6), angle_bits: Some(32), ..Default::default() }, Some(vec![1, 17, 33]))?;
    Ok(out)
}

/// The texture-filter grid of `verify --all`: the smallest and largest widths and some in
/// between, each in the paper arithmetic without and with both reductions, and in lerp8, each
/// with the compact and the deep pipeline.
pub fn texture_grid() -> Result<Vec<TextureRtl>> {
    use golden::texture::{Arith, FilterConfig, FilterUnit};
    let mut out = Vec::new();
    for (b, c, f) in [(1u32, 1u32, 1u32), (4, 2, 3), (8, 4, 8), (12, 3, 10), (16, 1, 12)] {
        let plain = FilterConfig { arith: Arith::Paper, texel_bits: b, channels: c, frac_bits: f, weight_threshold: 0, merge_msbs: 0 };
        let reduced = FilterConfig { weight_threshold: FilterConfig::threshold_raw(0.1, f).max(1), merge_msbs: b.div_ceil(2), ..plain.clone() };
        let lerp = FilterConfig { arith: Arith::Lerp8, ..plain.clone() };
        for cfg in [plain, reduced, lerp] {
            let name = TextureRtl::default_name(&cfg, None);
            let rtl = TextureRtl::new(FilterUnit::new(cfg)?, name);
            let deep = crate::rtl::texture::TexturePipeline::Deep;
            out.push(TextureRtl { name: format!("{}{}", rtl.name, deep.name_suffix()), pipeline: deep, ..rtl.clone() });
            out.push(rtl);
        }
    }
    Ok(out)
}

/// The rotation wrapper with every stream option: non-blocking, aclken, TLAST and 5 user bits.
fn full_stream_options() -> crate::rtl::axis::AxisOptions {
    crate::rtl::axis::AxisOptions { flow: crate::rtl::axis::Flow::NonBlocking, aclken: true, tlast: true, user_bits: 5 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The matrix of `verify --all` builds: every package has its own name (they share the
    /// build folder), every CORDIC choice is legal, and it holds the baselines and the staged
    /// front ends beside the presets.
    #[test]
    fn the_full_matrix_builds_with_unique_names() {
        let jobs = full_matrix(Path::new("astronaut.png")).unwrap();
        let mut names: Vec<&str> = jobs.iter().map(|(j, _)| j.name()).collect();
        let n = names.len();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), n, "two packages of the matrix share a name");
        for (j, _) in &jobs {
            if let Job::Cordic(r, _) = j {
                r.check().unwrap();
            }
        }
        for want in ["cordic2d_cascade_paper", "cordic2d_cascade_accurate", "cordic_paper_pipelined_fs1", "cordic_paper_pipelined_fs2", "cordic_accurate_pipelined_fs2", "cordic_paper_pipelined_fs2_rr", "cordic_paper_pipelined_fs1_rr_is2", "cordic_accurate_pipelined_ro_is2", "cordic_paper_pipelined_fs1_rr_is2_cg", "cordic_paper_iterative_rr", "cordic_paper_pipelined_axis", "cordic_accurate_iterative_redundant_axis", "cordic2d_cascade_paper_axis", "cordic_paper_pipelined_axis_nb_ken_last_u5", "cordic_paper_iterative_axis_nb_ken_last_u5", "cordic2d_cascade_paper_axis_nb_ken_last_u5"] {
            assert!(names.contains(&want), "{want} is not in the matrix");
        }
        let cascades = jobs.iter().filter(|(j, _)| matches!(j, Job::Cascade(..))).count();
        // Each preset alone, behind the plain wrapper and behind the one with every option.
        assert_eq!(cascades, 2 * 3 + cascade_grid().unwrap().len());
        // The widest and the narrowest cascade, and a one-iteration one.
        let widths: Vec<u32> = cascade_grid().unwrap().iter().map(|c| c.core.config().width).collect();
        assert!(widths.contains(&4) && widths.contains(&32));
        assert!(cascade_grid().unwrap().iter().any(|c| c.core.config().iterations == 1));
    }
}
