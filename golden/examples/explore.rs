use golden::cordic::*;
fn main() {
    for p in [Preset::Paper, Preset::Accurate] {
        let c = Cordic::preset(p);
        println!("{:?} F={} n={}", c.config(), c.frac_bits(), c.state_bits());
        for &m in &c.config().modes.clone() {
            let b = c.bound(m);
            let mut st = reference::ErrorStats::default();
            let a = c.config().angle_bits;
            let pm = c.phi_max_raw();
            let step = if a > 12 { 1i64 << (a - 12) } else { 1 };
            let mut th = -(1i64 << (a-1));
            while th < (1i64 << (a-1)) {
                let mut ph = -pm;
                while ph <= pm { st.add(&c, th, ph, m); ph += step; }
                th += step;
            }
            println!("iters {m}: bound {:.3} (rad {:.3}) measured max {:.3} mean {:.3} rms {:.3} normdev {:.3}  {:?}", b.ulps, b.radians_ulps, st.max, st.mean(), st.rms(), st.max_norm_dev, b);
        }
    }
}
