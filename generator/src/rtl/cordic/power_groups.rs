//! How the power flow splits a CORDIC package into parts ([`CordicRtl::power_spec`]).

use testbench::power::{GroupRule, PowerSpec};

use super::emitter::CordicRtl;
use super::options::Gating;
use crate::rtl::emit::Arch;

impl CordicRtl {
    /// How the power flow splits this core into parts: the modules kept apart through mapping
    /// and the name rules of each group (the names the templates give).
    pub fn power_spec(&self) -> PowerSpec {
        let m = &self.name;
        let g = |name: String, prefixes: &[&str], frontend: bool| GroupRule { name, prefixes: prefixes.iter().map(|p| p.to_string()).collect(), frontend };
        let mut keep = vec![format!("{m}_rom"), format!("{m}_finish")];
        if self.front_stages() == 0 {
            keep.push(format!("{m}_front"));
        }
        if self.gating == Gating::Latch {
            keep.push(format!("{m}_icg"));
        }
        if self.arch == Arch::Iterative {
            // The iterative core's datapath modules take no constant inputs: keeping them apart
            // through mapping costs nothing and names every one of their cells.
            keep.extend(["rotate", "angle", "atan"].iter().map(|x| format!("{m}_{x}")));
        }
        let mut front: Vec<String> = ["u_front.", "coarse", "fe0_", "u_fe_", "v_in", "a_in", "rt_in", "rp_in", "it_in"].iter().map(|s| s.to_string()).collect();
        for k in 1..=self.front_stages() {
            front.extend([format!("fe{k}_"), format!("fr{k}_"), format!("efe{k}"), format!("u_cg_fe{k}."), format!("gclk_fe{k}")]);
        }
        let front: Vec<&str> = front.iter().map(String::as_str).collect();
        let mut groups = vec![g("front end".into(), &front, true)];
        let c = self.core.config();
        match self.arch {
            Arch::Pipelined => {
                groups.push(g(
                    "ROM and stage 0".into(),
                    &["u_rom.", "rom_", "romr_", "rq_", "erq", "u_cgrq.", "gclkrq", "v_s0", "it_s0", "rt_s0", "rp_s0", "s0_", "e0", "e0a", "u_cg0.", "u_cg0a.", "gclk0", "gclk0a"],
                    true,
                ));
                for k in 1..=(c.iterations - c.rom_iterations) {
                    let ps: Vec<String> = ["u_rot_", "u_rota_", "u_rotb_", "u_at_", "u_ap_", "u_cg_v", "u_cg_a", "u_cg_hd", "u_cg_ha", "u_cg_hr"]
                        .iter()
                        .map(|p| format!("{p}{k}."))
                        .chain(["s", "o", "n", "h", "pa"].iter().map(|p| format!("{p}{k}_")))
                        .chain(["fi", "q"].iter().map(|p| format!("{p}{k}_")))
                        .chain(["u_fx_", "u_cg_r"].iter().map(|p| format!("{p}{k}{}", if *p == "u_fx_" { "_" } else { "." })))
                        .chain(
                            [
                                "run_", "cont_", "ev_", "ea_", "ex_", "er_", "fin_", "t_neg_", "p_neg_", "rt_next_", "rp_next_", "gclk_v", "gclk_a", "gclk_r",
                                "ehd_", "ehr_", "evb_", "eab_", "exb_", "erb_", "gclk_hd", "gclk_ha", "gclk_hr",
                            ]
                                .iter()
                                .map(|p| format!("{p}{k}")),
                        )
                        .collect();
                    let ps: Vec<&str> = ps.iter().map(String::as_str).collect();
                    groups.push(g(format!("stage {k} (iteration {})", c.rom_iterations + k - 1), &ps, false));
                }
                groups.push(g("finish and output".into(), &["u_fin_", "q_", "f_", "x", "y", "z", "out_valid", "eo", "u_cg_o.", "gclk_o"], false));
            }
            Arch::Iterative => {
                groups.push(g("ROM".into(), &["u_rom.", "rom_", "romr_", "rq_", "pend", "take", "erq", "u_cgrq.", "gclkrq", "l_start", "l_iters", "l_rt", "l_rp"], true));
                groups.push(g(
                    "iteration stage".into(),
                    &["u_rot.", "u_at.", "u_ap.", "u_atan.", "s_", "n_", "i", "j", "it", "rt", "rp", "alpha", "t_neg", "p_neg", "rt_next", "rp_next", "last", "has_iter", "running", "u_cg_s.", "gclk_s", "es"],
                    false,
                ));
                groups.push(g("final state, finish and output".into(), &["u_fin_", "f_", "fin", "ef", "u_cg_f.", "gclk_f", "q_", "x", "y", "z", "done", "eo", "u_cg_o.", "gclk_o"], false));
            }
        }
        PowerSpec { keep, groups, unit: "vector".into() }
    }
}
