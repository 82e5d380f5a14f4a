//! The perception side of the paper's system (section 4): the spatio-velocity contrast
//! sensitivity function, the conversions from screen motion and texture detail to the units it
//! takes, the decision rules of the adaptive controller as data, and the energy model that
//! turns the renderer's operation counters into the power the choices save.
//!
//! CSF (Kelly 1979 in the form Daly 1998 uses; NOTES.md):
//! `CSF(rho, v) = c0 k c2 v (2 pi c1 rho)^2 exp(-4 pi c1 rho / rho_max)`,
//! `k = 6.1 + 7.3 |log10(c2 v / 3)|^3`, `rho_max = 45.9 / (c2 v + 2)`, c0 = 1.14, c1 = 0.67,
//! c2 = 1.7; rho in cycles per degree, v the retinal velocity in degrees per second. The eye
//! never holds perfectly still: the velocity is floored at Daly's drift of 0.15 deg/s (without
//! it a still object would have zero sensitivity). No smooth-pursuit tracking is modelled: the
//! paper's premise is that the viewer does not follow every moving object.

mod csf;
mod energy;
mod rules;

pub use csf::*;
pub use energy::*;
pub use rules::*;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csf_reproduces_the_hand_computed_values() {
        // NOTES.md: v = 1: CSF(1) = 108.2, CSF(4) = 226.0, CSF(10) = 24.1; v = 10: CSF(1) = 97.1, CSF(4) = 0.04.
        let p = CsfParams::default();
        for (rho, v, want, tol) in [(1.0, 1.0, 108.2, 0.05), (4.0, 1.0, 226.0, 0.05), (10.0, 1.0, 24.1, 0.05), (1.0, 10.0, 97.1, 0.05), (4.0, 10.0, 0.04, 0.005)] {
            let got = csf(rho, v, &p);
            assert!((got - want).abs() <= tol, "CSF({rho}, {v}) = {got}, NOTES.md says {want}");
        }
        assert!(csf(4.0, 0.0, &p) > 0.0, "the drift floor keeps a still object visible");
    }

    #[test]
    fn rules_pick_the_papers_modes() {
        let r = Rules::default();
        let still = Observation { speed_px: 0.0, distance: 5.0, velocity_deg_s: 0.0, rho_cpd: Some(8.0) };
        let d = r.decide(&still, &Overrides::default());
        assert_eq!(d, Decision { gouraud: false, fast_phong: false, cordic_iters: 10, bilinear: false });
        let fast_far = Observation { speed_px: 35.0, distance: 60.0, velocity_deg_s: 60.0, rho_cpd: Some(8.0) };
        let d = r.decide(&fast_far, &Overrides::default());
        assert_eq!(d, Decision { gouraud: true, fast_phong: true, cordic_iters: 6, bilinear: true });
        assert_eq!(r.iters_for_blur(9.9), 10);
        assert_eq!(r.iters_for_blur(10.0), 8);
        assert_eq!(r.iters_for_blur(29.0), 8);
        let forced = Overrides { gouraud: Force::Off, bilinear: Force::Off, cordic: Force::Off, fast_phong: Force::On };
        assert_eq!(r.decide(&fast_far, &forced), Decision { gouraud: false, fast_phong: true, cordic_iters: 10, bilinear: false });
        assert_eq!(r.decide(&still, &Overrides { gouraud: Force::On, ..Default::default() }).gouraud, true);
    }

    #[test]
    fn a_control_map_picks_the_nearer_slower_cell_and_full_quality_outside() {
        let m = ControlMap {
            objects: vec!["t".into()],
            distances: vec![5.0, 20.0],
            speeds: vec![0.0, 10.0],
            modes: vec![vec!["phong@10".parse().unwrap(), "fast-phong@8".parse().unwrap()], vec!["phong@8+bilinear".parse().unwrap(), "gouraud+bilinear".parse().unwrap()]],
            energy_pct: Vec::new(),
        };
        let r = Rules { maps: vec![m.clone()], ..Rules::default() };
        r.validate().unwrap();
        let obs = |distance: f64, speed_px: f64| Observation { speed_px, distance, velocity_deg_s: 0.0, rho_cpd: None };
        let none = Overrides::default();
        assert_eq!(m.cell(19.9, 9.9), Some((0, 0)));
        assert_eq!(m.cell(20.0, 10.0), Some((1, 1)));
        assert_eq!(m.cell(500.0, 500.0), Some((1, 1)));
        assert_eq!((m.cell(4.9, 3.0), m.cell(30.0, -1.0)), (None, None));
        let full = Decision { gouraud: false, fast_phong: false, cordic_iters: 10, bilinear: false };
        assert_eq!(r.decide_object("t", &obs(4.0, 50.0), &none), full, "nearer than the map: full quality");
        assert_eq!(r.decide_object("t", &obs(30.0, 12.0), &none), Decision { gouraud: true, fast_phong: false, cordic_iters: 10, bilinear: true });
        assert_eq!(r.decide_object("t", &obs(6.0, 12.0), &none), Decision { gouraud: false, fast_phong: true, cordic_iters: 8, bilinear: false });
        assert_eq!(r.decide_object("t", &obs(6.0, 12.0), &Overrides { cordic: Force::Off, ..none }).cordic_iters, 10);
        // An object the map does not name follows the rules.
        assert_eq!(r.decide_object("u", &obs(30.0, 12.0), &none), r.decide(&obs(30.0, 12.0), &none));
        // The text form round-trips through TOML; bad maps name the key.
        let text = toml::to_string(&r).unwrap();
        assert_eq!(toml::from_str::<Rules>(&text).unwrap(), r, "{text}");
        for bad in ["phong@x", "gourad", "phong@0", "phong+trilinear"] {
            assert!(bad.parse::<Mode>().is_err(), "{bad}");
        }
        let short = Rules { maps: vec![ControlMap { modes: vec![vec![]], ..m.clone() }], ..Rules::default() };
        assert!(short.validate().unwrap_err().message.starts_with("map 0: `modes` needs 2 rows"));
        let twice = Rules { maps: vec![m.clone(), m], ..Rules::default() };
        assert!(twice.validate().unwrap_err().message.contains("object `t` is in an earlier map"));
    }

    #[test]
    fn energy_follows_the_work() {
        let m = EnergyModel::default();
        let w = Work { lighting_evaluations: 10, specular_evaluations: 10, shininess: 256.0, ..Default::default() };
        let e = m.energy(&w);
        assert_eq!(e.lighting, 90.0);
        assert_eq!(e.specular, 120.0, "8 multiplications for s = 256");
        let f = m.energy(&Work { fast_phong: true, ..w.clone() });
        assert_eq!(f.specular, 75.0, "Eq. 11: 1 + 1 + 1.5 + 4 = 7.5");
        let c10 = m.energy(&Work { cordic_vectors: 1, cordic_iterations: 10, ..Default::default() }).normals;
        let c6 = m.energy(&Work { cordic_vectors: 1, cordic_iterations: 6, ..Default::default() }).normals;
        assert_eq!((c10, c6), (140.0, 84.0));
        let t3 = EnergyModel { table_3: true, ..m.clone() };
        let r = t3.energy(&Work { cordic_vectors: 1, cordic_iterations: 6, ..Default::default() }).normals / c10;
        assert!((r - 0.5 / 2.24).abs() < 1e-12, "Table 3: 6 iterations cost 22% of 10");
        let tex = Work { macs_performed: 8, blends: 1, ..Default::default() };
        assert!((m.energy(&Work { dvs: true, ..tex.clone() }).texture - 0.4096 * m.energy(&tex).texture).abs() < 1e-12);
    }
}
