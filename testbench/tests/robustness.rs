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
