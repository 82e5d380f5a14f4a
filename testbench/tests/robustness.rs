//! The testbench crate's parsers, tried with what a user can hand them: a Liberty file and a
//! package's params.json of arbitrary text, and valid ones with one value broken. None
//! panics, and each refusal names the file.

use proptest::prelude::*;
use testbench::package::Package;
use testbench::power::liberty;

/// A small valid Liberty library: units, one combinational cell, one flip-flop.
const LIB: &str = r#"library (tiny) {
  time_unit : "1ns" ;
  voltage_unit : "1V" ;
  current_unit : "1uA" ;
  capacitive_load_unit (1, pf) ;
  leakage_power_unit : "1nW" ;
  nom_voltage : 1.8 ;
  cell (INVX1) {
    area : 16 ;
    cell_leakage_power : 0.1 ;
    pin (A) { direction : input ; capacitance : 0.002 ; }
    pin (Y) { direction : output ; function : "(!A)" ;
      internal_power () { related_pin : "A" ;
        rise_power (scalar) { values ("0.01") ; }
        fall_power (scalar) { values ("0.01") ; } }
    }
  }
}
"#;

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn a_liberty_file_of_arbitrary_text_is_refused_naming_it(text in "\\PC{0,400}") {
        if let Err(e) = liberty::Library::parse(&text, "x.lib") {
            prop_assert!(format!("{e:#}").contains("x.lib"), "{:#}", e);
        }
    }

    #[test]
    fn a_liberty_file_with_one_character_changed_is_refused_naming_it(at in 0usize..2000, c in "[ -~]") {
        let mut t: Vec<char> = LIB.chars().collect();
        let k = at % t.len();
        t[k] = c.chars().next().unwrap();
        let text: String = t.into_iter().collect();
        if let Err(e) = liberty::Library::parse(&text, "y.lib") {
            prop_assert!(format!("{e:#}").contains("y.lib"), "{:#}", e);
        }
    }

    #[test]
    fn a_params_json_of_arbitrary_text_is_refused_naming_it(text in "\\PC{0,300}") {
        let d = std::env::temp_dir().join(format!("agr-robust-params-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("params.json"), &text).unwrap();
        if let Err(e) = Package::open(&d) {
            prop_assert!(format!("{e:#}").contains("params.json"), "{:#}", e);
        }
    }

    #[test]
    fn a_params_json_with_one_field_broken_is_refused_naming_it(field in 0usize..6, value in prop_oneof![Just("null"), Just("1"), Just("\"\""), Just("[]"), Just("{}"), Just("\"../x\"")]) {
        let d = std::env::temp_dir().join(format!("agr-robust-params1-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("p.v"), "module p; endmodule\n").unwrap();
        let mut v = serde_json::json!({"generator": "agr 0", "name": "p", "top": "p", "core": "cordic", "arch": "pipelined", "modules": ["p.v"]});
        let keys = ["generator", "name", "top", "core", "arch", "modules"];
        v[keys[field]] = serde_json::from_str(value).unwrap();
        std::fs::write(d.join("params.json"), v.to_string()).unwrap();
        if let Err(e) = Package::open(&d) {
            prop_assert!(format!("{e:#}").contains("params.json"), "{:#}", e);
        }
    }
}

#[test]
fn the_library_the_mutations_start_from_is_valid() {
    let l = liberty::Library::parse(LIB, "tiny.lib").unwrap_or_else(|e| panic!("{e:#}"));
    assert!(format!("{l:?}").contains("INVX1"));
}

/// A netlist of three bits: `a`, and `b[1:0]`.
fn tiny_netlist() -> testbench::power::netlist::Netlist {
    let mut net_names = std::collections::HashMap::new();
    net_names.insert("a".to_string(), vec![Some(0)]);
    net_names.insert("b".to_string(), vec![Some(1), Some(2)]);
    testbench::power::netlist::Netlist {
        top: "dut".into(),
        instances: Vec::new(),
        nets: 3,
        net_names,
        bit_name: vec!["a".into(), "b[0]".into(), "b[1]".into()],
        inputs: Vec::new(),
        outputs: Vec::new(),
        groups: Vec::new(),
    }
}

/// A VCD of `tiny_netlist` in Icarus' layout: `a` rises at 10 ns and falls at 20 ns, `b`
/// goes 00 -> 11 -> 01.
const VCD: &str = "$timescale 1ns $end\n$scope module tb $end\n$scope module dut $end\n$var wire 1 ! a $end\n$var wire 2 \" b [1:0] $end\n$upscope $end\n$upscope $end\n$enddefinitions $end\n#0\n0!\nb00 \"\n#10\n1!\nb11 \"\n#20\n0!\nb1 \"\n";

#[test]
fn the_vcd_the_mutations_start_from_counts_every_transition() {
    let a = testbench::power::energy::read_vcd(VCD.as_bytes(), &["tb", "dut"], &tiny_netlist()).unwrap_or_else(|e| panic!("{e:#}"));
    // Counted by hand from the text above: bit 0 (a) 0->1->0; b[0] 0->1 (stays 1); b[1] 0->1->0.
    assert_eq!((a.rises.clone(), a.falls.clone()), (vec![1, 1, 1], vec![1, 0, 1]));
    assert_eq!((a.toggles(), a.time_ns), (5, 20.0));
    // The scope must be there, and every netlist bit must be in the dump.
    let e = testbench::power::energy::read_vcd(VCD.as_bytes(), &["tb", "nope"], &tiny_netlist()).unwrap_err();
    assert!(format!("{e:#}").contains("tb.nope"), "{e:#}");
    let e = testbench::power::energy::read_vcd(VCD.replace("$var wire 1 ! a $end\n", "").as_bytes(), &["tb", "dut"], &tiny_netlist()).unwrap_err();
    assert!(format!("{e:#}").contains("lacks nets"), "{e:#}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn a_vcd_of_arbitrary_bytes_is_read_or_refused(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        if let Err(e) = testbench::power::energy::read_vcd(bytes.as_slice(), &["tb", "dut"], &tiny_netlist()) {
            let m = format!("{e:#}");
            prop_assert!(!m.is_empty());
        }
    }

    #[test]
    fn a_vcd_with_one_byte_changed_or_cut_is_read_or_refused(at in 0usize..400, byte in any::<u8>(), cut in proptest::option::of(0usize..400)) {
        let mut b = VCD.as_bytes().to_vec();
        let k = at % b.len();
        b[k] = byte;
        if let Some(c) = cut {
            b.truncate(c % b.len());
        }
        match testbench::power::energy::read_vcd(b.as_slice(), &["tb", "dut"], &tiny_netlist()) {
            // What is read never counts more transitions than the dump can hold.
            Ok(a) => prop_assert!(a.toggles() <= 8 && a.time_ns.is_finite()),
            Err(e) => {
                let m = format!("{e:#}");
                prop_assert!(!m.is_empty());
            }
        }
    }
}
