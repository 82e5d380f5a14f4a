//! The parsers of the generator crate, tried with what a user can hand them: an `agr eval`
//! input line of arbitrary bytes, and a valid line with one value broken. None panics, and a
//! refusal says what is wrong in the input's own terms (a field by its name, a column).

use proptest::prelude::*;

#[derive(serde::Deserialize, Debug)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct In {
    theta: f64,
    phi: f64,
    iters: Option<u32>,
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    #[test]
    fn an_eval_line_of_arbitrary_bytes_is_answered_or_refused(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        if let Err(e) = generator::cli::parse_record::<In>(&bytes) {
            let m = format!("{e:#}");
            prop_assert!(!m.is_empty() && !m.contains("struct In") && !m.contains("line 1 column"), "{}", m);
        }
    }

    #[test]
    fn an_eval_line_with_one_value_broken_names_the_field(field in 0usize..3, value in prop_oneof![Just("null"), Just("\"x\""), Just("[]"), Just("{}"), Just("-1"), Just("1e400"), Just("4294967296"), Just("true")]) {
        let v = serde_json::json!({"theta": 0.5, "phi": 0.25, "iters": 8});
        let keys = ["theta", "phi", "iters"];
        let text = v.to_string().replace(&format!("\"{}\":{}", keys[field], v[keys[field]]), &format!("\"{}\":{value}", keys[field]));
        match generator::cli::parse_record::<In>(text.as_bytes()) {
            Ok(r) => prop_assert!(r.theta.is_finite() && r.phi.is_finite()),
            Err(e) => {
                let m = format!("{e:#}");
                prop_assert!(m.contains(keys[field]) || m.contains("column"), "{}: {}", text, m);
            }
        }
    }
}
