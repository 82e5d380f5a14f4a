//! Verilog simulation models of a Liberty library's cells, written from the cells' own
//! `function`, `three_state`, `ff` and `latch` descriptions: plain continuous assignments and
//! edge-triggered processes, no UDPs and no timing, every state element starting at 0. The
//! gate-level netlist simulates with these on Icarus Verilog at zero delay.

use std::fmt::Write as _;

use anyhow::{bail, Context, Result};

use super::liberty::{Direction, Library, Sequential};

/// A Liberty boolean expression as a fully parenthesized Verilog expression. Operators, by
/// precedence: `!` and postfix `'` (not), `^` (xor), `&`, `*` or juxtaposition (and), `|` or
/// `+` (or); constants 0 and 1.
pub fn to_verilog(expr: &str, rename: &dyn Fn(&str) -> String) -> Result<String> {
    #[derive(Clone, Debug, PartialEq)]
    enum T {
        Id(String),
        Op(char),
    }
    let mut toks = Vec::new();
    let cs: Vec<char> = expr.chars().collect();
    let mut i = 0;
    while i < cs.len() {
        let c = cs[i];
        if c.is_whitespace() {
            i += 1;
        } else if "!'^&*|+()".contains(c) {
            toks.push(T::Op(c));
            i += 1;
        } else if c.is_ascii_alphanumeric() || c == '_' || c == '[' || c == ']' || c == '.' {
            let s = i;
            while i < cs.len() && (cs[i].is_ascii_alphanumeric() || "_[].".contains(cs[i])) {
                i += 1;
            }
            toks.push(T::Id(cs[s..i].iter().collect()));
        } else {
            bail!("function `{expr}`: unexpected `{c}`");
        }
    }
    // Insert the implicit AND of juxtaposed operands.
    let mut t2: Vec<T> = Vec::new();
    for t in toks {
        let ends_operand = matches!(t2.last(), Some(T::Id(_)) | Some(T::Op(')')) | Some(T::Op('\'')));
        let starts_operand = matches!(t, T::Id(_) | T::Op('(') | T::Op('!'));
        if ends_operand && starts_operand {
            t2.push(T::Op('&'));
        }
        t2.push(t);
    }
    struct P<'a> {
        t: &'a [T],
        i: usize,
        expr: &'a str,
        rename: &'a dyn Fn(&str) -> String,
    }
    impl P<'_> {
        fn or(&mut self) -> Result<String> {
            let mut a = self.and()?;
            while matches!(self.t.get(self.i), Some(T::Op('|')) | Some(T::Op('+'))) {
                self.i += 1;
                a = format!("({a} | {})", self.and()?);
            }
            Ok(a)
        }
        fn and(&mut self) -> Result<String> {
            let mut a = self.xor()?;
            while matches!(self.t.get(self.i), Some(T::Op('&')) | Some(T::Op('*'))) {
                self.i += 1;
                a = format!("({a} & {})", self.xor()?);
            }
            Ok(a)
        }
        fn xor(&mut self) -> Result<String> {
            let mut a = self.unary()?;
            while matches!(self.t.get(self.i), Some(T::Op('^'))) {
                self.i += 1;
                a = format!("({a} ^ {})", self.unary()?);
            }
            Ok(a)
        }
        fn unary(&mut self) -> Result<String> {
            let mut a = match self.t.get(self.i).cloned() {
                Some(T::Op('!')) => {
                    self.i += 1;
                    format!("(~{})", self.unary()?)
                }
                Some(T::Op('(')) => {
                    self.i += 1;
                    let e = self.or()?;
                    if self.t.get(self.i) != Some(&T::Op(')')) {
                        bail!("function `{}`: `(` never closed", self.expr);
                    }
                    self.i += 1;
                    e
                }
                Some(T::Id(s)) => {
                    self.i += 1;
                    match s.as_str() {
                        "0" => "1'b0".into(),
                        "1" => "1'b1".into(),
                        _ => (self.rename)(&s),
                    }
                }
                _ => bail!("function `{}`: operand expected", self.expr),
            };
            while self.t.get(self.i) == Some(&T::Op('\'')) {
                self.i += 1;
                a = format!("(~{a})");
            }
            Ok(a)
        }
    }
    let mut p = P { t: &t2, i: 0, expr, rename };
    let e = p.or()?;
    if p.i != t2.len() {
        bail!("function `{expr}`: unexpected text after the expression");
    }
    Ok(e)
}

fn ident(s: &str) -> String {
    if s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') && !s.starts_with(|c: char| c.is_ascii_digit()) {
        s.to_string()
    } else {
        format!("\\{s} ")
    }
}

fn seq_model(out: &mut String, s: &Sequential, pins: &dyn Fn(&str) -> String) -> Result<()> {
    let st = ident(&s.state);
    let stn = ident(&s.state_n);
    writeln!(out, "    reg {st} = 1'b0;")?;
    writeln!(out, "    wire {stn} = ~{st};")?;
    let clk = to_verilog(&s.clock, pins)?;
    let data = to_verilog(&s.data, pins)?;
    let clr = s.clear.as_deref().map(|c| to_verilog(c, pins)).transpose()?;
    let pre = s.preset.as_deref().map(|c| to_verilog(c, pins)).transpose()?;
    writeln!(out, "    wire agr_ck = {clk};")?;
    if let Some(c) = &clr {
        writeln!(out, "    wire agr_clr = {c};")?;
    }
    if let Some(p) = &pre {
        writeln!(out, "    wire agr_pre = {p};")?;
    }
    let async_set = |out: &mut String| -> Result<()> {
        if clr.is_some() {
            writeln!(out, "        if (agr_clr) {st} <= 1'b0; else")?;
        }
        if pre.is_some() {
            writeln!(out, "        if (agr_pre) {st} <= 1'b1; else")?;
        }
        Ok(())
    };
    if s.latch {
        writeln!(out, "    always @* begin")?;
        async_set(out)?;
        writeln!(out, "        if (agr_ck) {st} <= {data};")?;
        writeln!(out, "    end")?;
    } else {
        let mut ev = "posedge agr_ck".to_string();
        if clr.is_some() {
            ev += " or posedge agr_clr";
        }
        if pre.is_some() {
            ev += " or posedge agr_pre";
        }
        writeln!(out, "    always @({ev}) begin")?;
        async_set(out)?;
        writeln!(out, "        {st} <= {data};")?;
        writeln!(out, "    end")?;
    }
    Ok(())
}

/// One Verilog file with a model of every cell of the library that has a logic function.
pub fn models(lib: &Library) -> Result<String> {
    let mut out = String::new();
    writeln!(out, "// Cell models of liberty library `{}`, written by agr from the cells' functions.", lib.name)?;
    writeln!(out, "// Zero delay; flip-flops and latches start at 0.")?;
    writeln!(out, "`timescale 1ns / 1ps")?;
    for c in lib.cells.values() {
        if c.outputs().all(|p| p.function.is_none()) {
            continue; // fillers, antenna cells, ...
        }
        let ports: Vec<String> = c.pins.keys().map(|p| ident(p)).collect();
        writeln!(out, "module {} ({});", ident(&c.name), ports.join(", "))?;
        for p in c.pins.values() {
            let d = match p.direction {
                Direction::Input => "input",
                Direction::Output => "output",
                Direction::Inout => "inout",
            };
            writeln!(out, "    {d} wire {};", ident(&p.name))?;
        }
        let names = |s: &str| ident(s);
        if let Some(s) = &c.seq {
            seq_model(&mut out, s, &names).with_context(|| format!("cell {}", c.name))?;
        }
        for p in c.outputs() {
            let Some(f) = &p.function else { continue };
            let e = to_verilog(f, &names).with_context(|| format!("cell {} pin {}", c.name, p.name))?;
            match &p.three_state {
                Some(ts) => {
                    let z = to_verilog(ts, &names).with_context(|| format!("cell {} pin {}", c.name, p.name))?;
                    writeln!(out, "    assign {} = {z} ? 1'bz : {e};", ident(&p.name))?;
                }
                None => writeln!(out, "    assign {} = {e};", ident(&p.name))?,
            }
        }
        writeln!(out, "endmodule")?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(e: &str) -> String {
        to_verilog(e, &|s| s.to_string()).unwrap()
    }

    #[test]
    fn liberty_expressions() {
        assert_eq!(v("(!(A B))"), "(~(A & B))");
        assert_eq!(v("A'+B"), "((~A) | B)");
        // xor binds tighter than and, and tighter than or.
        assert_eq!(v("A B^C | D"), "((A & (B ^ C)) | D)");
        assert_eq!(v("!(S&B | !S&A)"), "(~((S & B) | ((~S) & A)))");
        assert_eq!(v("1"), "1'b1");
        assert!(to_verilog("(A", &|s| s.to_string()).is_err());
        assert!(to_verilog("A #", &|s| s.to_string()).is_err());
    }
}
