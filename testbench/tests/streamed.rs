//! The streamed vector writers write the same bytes as the in-memory files, for every shard,
//! for the CORDIC and the cascade, at the smallest and the preset widths.

use golden::cascade::{Cascade, CascadeParams};
use golden::cordic::{Cordic, CordicParams, Preset, RotationParams};
use testbench::vectors::{cascade, cordic};

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("agr-streamed-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_streamed_cordic_file_is_the_file_in_memory() {
    let d = scratch("cordic");
    let paper = CordicParams { rotation: RotationParams { preset: Some(Preset::Paper), ..Default::default() }, ..Default::default() }.resolve().unwrap().0;
    let smallest = CordicParams { rotation: RotationParams { width: Some(golden::cordic::MIN_WIDTH), ..Default::default() }, ..Default::default() }.resolve().unwrap().0;
    for cfg in [paper, smallest] {
        let core = Cordic::new(cfg).unwrap();
        // Random vectors past one batch, every shard of 3, and a small exhaustive sweep's shard.
        let runs: Vec<(u64, bool, Option<(u64, u64)>)> = vec![(0, false, None), (70_000, false, None), (1000, false, Some((2, 3))), (0, true, Some((5, 97)))];
        for (count, exhaustive, shard) in runs {
            let p = d.join("v.hex");
            let n = cordic::write_streamed(&core, count, 7, exhaustive, shard, &p).unwrap();
            let inputs = cordic::sharded_inputs(&core, count, 7, exhaustive, shard).unwrap();
            assert_eq!(n, inputs.len() as u64);
            let want = cordic::file(&core, &inputs, 7).render();
            assert!(std::fs::read_to_string(&p).unwrap() == want, "{count} {exhaustive} {shard:?}");
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_streamed_cascade_file_is_the_file_in_memory() {
    let d = scratch("cascade");
    let core = Cascade::new(CascadeParams::from(golden::cordic::RotationParams { preset: Some(Preset::Paper), ..Default::default() }).resolve().unwrap().0).unwrap();
    for (count, exhaustive, shard) in [(500u64, false, None), (500, false, Some((3, 4))), (0, true, Some((1, 101)))] {
        let p = d.join("c.hex");
        let n = cascade::write_streamed(&core, count, 3, exhaustive, shard, &p).unwrap();
        let inputs = cascade::inputs(&core, count, 3, exhaustive, shard).unwrap();
        assert_eq!(n, inputs.len() as u64);
        assert!(std::fs::read_to_string(&p).unwrap() == cascade::file(&core, &inputs, 3).render(), "{count} {exhaustive} {shard:?}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}
