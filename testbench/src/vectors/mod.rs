//! The golden-vector file: hex, one vector per line, readable by `$readmemh`.
//!
//! ```text
//! // agr golden vectors: core=cordic config=<hash> count=<n> seed=<s>
//! // fields (msb first): theta[A] phi[A] iters[I] err[1] x[W] y[W] z[W]
//! <count, as a word of the same width>
//! <vector 0>
//! ...
//! ```
//!
//! Each vector line is the concatenation of its fields as one hex number, so a testbench
//! slices it with constant part-selects.
//!
//! The same words can be written in binary ([`VectorFile::render_bin`]: no header, the count
//! word then the vectors, each word big-endian in whole bytes), which the testbenches read with
//! `$fread` (`+VECTORS_BIN=<path>`) an order of magnitude faster than `$readmemh` parses hex;
//! `agr verify` uses it for its own vector files.

use std::path::Path;

use anyhow::{bail, Context, Result};

pub mod cascade;
pub mod cordic;
pub mod texture;
pub mod vinterp;

/// Most vectors one file holds (after sharding): 2^28 are over 4 GB of hex (and, for the
/// callers that hold the inputs, 6.4 GB of memory). A larger sweep is written in shards
/// (`--shard K/M`).
pub const MAX_VECTORS: u64 = 1 << 28;

/// The layout of a vector word: field names and widths, most significant first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Layout {
    pub fields: Vec<(String, u32)>,
}

impl Layout {
    /// Total bits of one vector.
    pub fn bits(&self) -> u32 {
        self.fields.iter().map(|f| f.1).sum()
    }
    fn digits(&self) -> usize {
        self.bits().div_ceil(4) as usize
    }
    /// Pack one vector as hex digits (values are two's complement, wrapped to their field
    /// widths; fields of up to 64 bits, any number of them).
    pub fn pack_hex(&self, values: &[i64]) -> String {
        assert_eq!(values.len(), self.fields.len());
        let total = self.bits() as usize;
        let digits = self.digits();
        let mut bits = vec![false; digits * 4 - total];
        for ((_, w), &v) in self.fields.iter().zip(values) {
            for k in (0..*w).rev() {
                bits.push(k < 64 && (v >> k.min(63)) & 1 == 1 || (k >= 64 && v < 0));
            }
        }
        bits.chunks(4)
            .map(|n| {
                let d = n.iter().fold(0u32, |a, &b| (a << 1) | b as u32);
                char::from_digit(d, 16).unwrap()
            })
            .collect()
    }

    /// Bytes of one word in a binary vector file.
    pub fn word_bytes(&self) -> usize {
        self.bits().div_ceil(8) as usize
    }

    /// Append one vector as a big-endian word of [`Layout::word_bytes`] bytes (the bits of
    /// [`Layout::pack_hex`]'s number).
    pub fn pack_bytes(&self, values: &[i64], out: &mut Vec<u8>) {
        assert_eq!(values.len(), self.fields.len());
        let bits = self.bits();
        let n = bits.div_ceil(8) as usize;
        let start = out.len();
        out.resize(start + n, 0);
        let word = &mut out[start..];
        if bits <= 128 {
            // The fields, most significant first, into one number (a 128-bit field is all of it).
            let mut acc: u128 = 0;
            for ((_, w), &v) in self.fields.iter().zip(values) {
                let mask = u128::MAX.checked_shr(128 - w).unwrap_or(0);
                acc = acc.checked_shl(*w).unwrap_or(0) | ((v as i128 as u128) & mask);
            }
            for (k, b) in word.iter_mut().rev().enumerate() {
                *b = (acc >> (8 * k)) as u8;
            }
            return;
        }
        // Wider words: fields from the least significant (the last) up, bit by bit.
        let mut at = 0usize;
        for ((_, w), &v) in self.fields.iter().zip(values).rev() {
            for k in 0..*w {
                let bit = if k < 64 { (v >> k) & 1 == 1 } else { v < 0 };
                if bit {
                    let b = at + k as usize;
                    word[n - 1 - b / 8] |= 1 << (b % 8);
                }
            }
            at += *w as usize;
        }
    }

    /// Unpack one vector from hex digits; fields are sign-extended when `signed[i]`.
    pub fn unpack_hex(&self, hex: &str, signed: &[bool]) -> Option<Vec<i64>> {
        let total = self.bits() as usize;
        let mut bits = Vec::with_capacity(hex.len() * 4);
        for c in hex.chars() {
            let d = c.to_digit(16)?;
            for k in (0..4).rev() {
                bits.push((d >> k) & 1 == 1);
            }
        }
        if bits.len() < total || bits[..bits.len() - total].iter().any(|&b| b) {
            return None;
        }
        let mut pos = bits.len() - total;
        let mut out = Vec::with_capacity(self.fields.len());
        for (k, (_, w)) in self.fields.iter().enumerate() {
            let field = &bits[pos..pos + *w as usize];
            pos += *w as usize;
            let mut v: i64 = if signed[k] && field[0] { -1 } else { 0 };
            for &b in field {
                v = (v << 1) | b as i64;
            }
            out.push(v);
        }
        Some(out)
    }
}

/// The comment before the padding word at the end of a vector file.
const PAD_COMMENT: &str = "the testbench memory's last word, so that $readmemh fills its whole range (not a vector)";

/// The first word of a binary vector file: the count, big-endian in the layout's word bytes.
/// The elevations a rotation core's exhaustive sweep covers: every port word for a core with
/// range handling (fold or clamp, whose out-of-range words are inputs too), the legal
/// [-pi/2, pi/2] otherwise.
fn phi_sweep(core: &impl golden::cordic::AnglePorts) -> std::ops::RangeInclusive<i64> {
    let (half, pm) = (1i64 << (core.angle_bits() - 1), core.phi_max_raw());
    if core.phi_range().has_err() { -half..=half - 1 } else { -pm..=pm }
}

/// A random elevation of a rotation core: a legal one, and for a core with range handling a
/// quarter of them any port word (about half of those beyond +-pi/2).
fn random_phi(core: &impl golden::cordic::AnglePorts, rng: &mut impl rand::Rng) -> i64 {
    let pm = core.phi_max_raw();
    if core.phi_range().has_err() && rng.random_ratio(1, 4) {
        let half = 1i64 << (core.angle_bits() - 1);
        rng.random_range(-half..half)
    } else {
        rng.random_range(-pm..=pm)
    }
}

/// The `err` field of a rotation core's vectors (the range flag), when the core has it.
fn err_field(core: &impl golden::cordic::AnglePorts) -> Option<(String, u32)> {
    core.phi_range().has_err().then(|| ("err".to_string(), 1))
}

fn count_word(layout: &Layout, count: usize, out: &mut Vec<u8>) {
    let n = layout.word_bytes();
    out.extend((0..n).rev().map(|k| if k < 16 { ((count as u128) >> (8 * k)) as u8 } else { 0 }));
}

/// How many vectors a streamed writer evaluates at a time.
pub const BATCH: usize = 1 << 16;

/// What a vector file's header names.
#[derive(Clone, Debug)]
pub struct Header {
    pub core: String,
    pub config_hash: String,
    pub seed: u64,
    pub layout: Layout,
}

/// Write a vector file's text of `count` vectors to `w`: the header, then each vector that
/// `fill` hands to the `put` it is given, as a line. Fewer or more vectors than `count` is an
/// error (the header has said how many).
fn write_text(w: &mut dyn std::io::Write, head: &Header, count: u64, fill: impl FnOnce(&mut dyn FnMut(&[i64]) -> Result<()>) -> Result<()>) -> Result<()> {
    let d = head.layout.digits();
    writeln!(w, "// agr golden vectors: core={} config={} count={count} seed={}", head.core, head.config_hash, head.seed)?;
    let fields: Vec<String> = head.layout.fields.iter().map(|(n, b)| format!("{n}[{b}]")).collect();
    writeln!(w, "// fields (msb first): {}", fields.join(" "))?;
    writeln!(w, "{count:0d$x}")?;
    let mut written = 0u64;
    fill(&mut |v| {
        written += 1;
        w.write_all(head.layout.pack_hex(v).as_bytes())?;
        w.write_all(b"\n")?;
        Ok(())
    })?;
    anyhow::ensure!(written == count, "{written} vectors produced where the header counts {count}");
    // The testbench's memory is mem[0:depth]; a file that ends short of it makes Icarus warn
    // "Not enough words" on every run, so a shorter file sets the last word (never a vector).
    let depth = crate::sim::depth_of(&head.core);
    if count < depth as u64 {
        writeln!(w, "// {PAD_COMMENT}\n@{depth:x}\n{:0d$x}", 0)?;
    }
    Ok(())
}

/// [`write_text`] into `path`, atomically ([`crate::files::write_atomic_with`]) and streamed:
/// memory stays bounded whatever the count.
pub fn write_text_streamed(path: &Path, head: &Header, count: u64, fill: impl FnOnce(&mut dyn FnMut(&[i64]) -> Result<()>) -> Result<()>) -> Result<()> {
    let mut fill = Some(fill);
    crate::files::write_atomic_with(path, &mut |w| write_text(w, head, count, fill.take().context("the vectors are written once")?))
}

/// A vector file in memory.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VectorFile {
    pub core: String,
    pub config_hash: String,
    pub seed: u64,
    pub layout: Layout,
    pub vectors: Vec<Vec<i64>>,
}

impl VectorFile {
    /// The text of the file.
    pub fn render(&self) -> String {
        let head = Header { core: self.core.clone(), config_hash: self.config_hash.clone(), seed: self.seed, layout: self.layout.clone() };
        let mut text = Vec::with_capacity((self.vectors.len() + 4) * (self.layout.digits() + 1));
        write_text(&mut text, &head, self.vectors.len() as u64, |put| self.vectors.iter().try_for_each(|v| put(v)))
            .expect("writing into memory");
        String::from_utf8(text).expect("the text is ASCII")
    }

    /// Write the file atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        crate::files::write_atomic(path, self.render().as_bytes())
    }

    /// The binary form: the count word, then one word per vector, each big-endian in
    /// [`Layout::word_bytes`] bytes (what `$fread` fills a memory of that width with).
    pub fn render_bin(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity((self.vectors.len() + 1) * self.layout.word_bytes());
        count_word(&self.layout, self.vectors.len(), &mut out);
        for v in &self.vectors {
            self.layout.pack_bytes(v, &mut out);
        }
        out
    }

    /// Write the binary form (a testbench reads it with `+VECTORS_BIN=<path>`).
    pub fn write_bin(&self, path: &Path) -> Result<()> {
        crate::files::write_atomic(path, &self.render_bin())
    }

    /// Read a vector file; errors name the file and line.
    pub fn read(path: &Path, signed: &[bool]) -> Result<VectorFile> {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let mut lines = text.lines().enumerate();
        let (_, head) = lines.next().with_context(|| format!("{}: empty file", path.display()))?;
        let get = |key: &str| -> Result<String> {
            head.split_whitespace()
                .find_map(|t| t.strip_prefix(&format!("{key}=")).map(str::to_string))
                .with_context(|| format!("{}:1: header has no `{key}=`", path.display()))
        };
        let core = get("core")?;
        let config_hash = get("config")?;
        let seed = get("seed")?.parse().with_context(|| format!("{}:1: bad seed", path.display()))?;
        let (_, fl) = lines.next().with_context(|| format!("{}:2: no fields line", path.display()))?;
        let spec = fl.strip_prefix("// fields (msb first):").with_context(|| format!("{}:2: no fields line", path.display()))?;
        let mut fields = Vec::new();
        for f in spec.split_whitespace() {
            let (name, rest) = f.split_once('[').with_context(|| format!("{}:2: bad field `{f}`", path.display()))?;
            let bits: u32 = rest.trim_end_matches(']').parse().with_context(|| format!("{}:2: bad field `{f}`", path.display()))?;
            fields.push((name.to_string(), bits));
        }
        let layout = Layout { fields };
        if signed.len() != layout.fields.len() {
            bail!("{}:2: {} fields, expected {}", path.display(), layout.fields.len(), signed.len());
        }
        let (ln, cl) = lines.next().with_context(|| format!("{}:3: no count line", path.display()))?;
        let count = usize::from_str_radix(cl.trim(), 16).with_context(|| format!("{}:{}: bad count", path.display(), ln + 1))?;
        let mut vectors = Vec::with_capacity(count);
        for (ln, l) in lines {
            let l = l.trim();
            if l.is_empty() || l.starts_with("//") {
                continue;
            }
            if l.starts_with('@') {
                break; // the memory's last word (see `render`): no vector follows
            }
            let v = layout.unpack_hex(l, signed).with_context(|| format!("{}:{}: not a {}-bit hex vector: `{l}`", path.display(), ln + 1, layout.bits()))?;
            vectors.push(v);
        }
        if vectors.len() != count {
            bail!("{}: header says {count} vectors, file has {}", path.display(), vectors.len());
        }
        Ok(VectorFile { core, config_hash, seed, layout, vectors })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shard_is_built_alone_and_equals_the_shard_of_the_whole() {
        use golden::cordic::{AdderStyle, Cordic, CordicParams, RotationParams};
        let (cfg, _) = CordicParams { rotation: RotationParams { width: Some(4), ..Default::default() }, adder: Some(AdderStyle::Tree), ..Default::default() }.resolve().unwrap();
        let core = Cordic::new(cfg).unwrap();
        for exhaustive in [false, true] {
            let all = cordic::inputs(&core, 1000, 7, exhaustive).unwrap();
            for shard in [(1, 1), (1, 3), (3, 3), (2, 7)] {
                let whole = cordic::shard(all.clone(), Some(shard));
                let alone = cordic::sharded_inputs(&core, 1000, 7, exhaustive, Some(shard)).unwrap();
                assert_eq!(whole, alone, "exhaustive {exhaustive}, shard {shard:?}");
            }
        }
        // Past the per-file limit: an error naming the parameter, unless sharded below it.
        let e = cordic::sharded_inputs(&core, MAX_VECTORS + 1, 7, false, None).unwrap_err();
        assert!(e.to_string().contains("`count`"), "{e}");
        // The cascade's vectors shard the same way.
        let cas = golden::cascade::Cascade::new(golden::cascade::CascadeParams::from(golden::cordic::RotationParams { width: Some(4), ..Default::default() }).resolve().unwrap().0).unwrap();
        for exhaustive in [false, true] {
            let all = cascade::inputs(&cas, 1000, 7, exhaustive, None).unwrap();
            for shard in [(1, 1), (1, 3), (3, 3), (2, 7)] {
                assert_eq!(cordic::shard(all.clone(), Some(shard)), cascade::inputs(&cas, 1000, 7, exhaustive, Some(shard)).unwrap(), "cascade, exhaustive {exhaustive}, shard {shard:?}");
            }
        }
        let e = cascade::inputs(&cas, MAX_VECTORS + 1, 7, false, None).unwrap_err();
        assert!(e.to_string().contains("`count`"), "{e}");
    }

    /// The binary word of a vector is the hex line's number, in bytes: for layouts of odd and
    /// wide fields (over 64 bits: sign-filled), values of every sign.
    #[test]
    fn binary_words_are_the_hex_numbers() {
        let layouts = [vec![1u32], vec![3, 5], vec![128], vec![100, 28], vec![12, 12, 4, 10, 10, 10], vec![7, 64, 60, 1], vec![70, 9], vec![128, 128, 8, 8, 2]];
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        for fields in layouts {
            let layout = Layout { fields: fields.iter().enumerate().map(|(k, &b)| (format!("f{k}"), b)).collect() };
            for _ in 0..200 {
                let values: Vec<i64> = fields
                    .iter()
                    .map(|_| {
                        x ^= x << 13;
                        x ^= x >> 7;
                        x ^= x << 17;
                        x as i64
                    })
                    .collect();
                let mut bytes = Vec::new();
                layout.pack_bytes(&values, &mut bytes);
                assert_eq!(bytes.len(), layout.bits().div_ceil(8) as usize);
                let hex: String = bytes.iter().map(|b| format!("{b:02x}")).collect();
                let want = layout.pack_hex(&values);
                assert_eq!(&hex[hex.len() - want.len()..], want, "{fields:?} {values:?}");
                assert!(hex[..hex.len() - want.len()].chars().all(|c| c == '0'));
            }
        }
        // The CORDIC's and the cascade's direct packing: the file's binary form.
        use golden::cordic::{Cordic, CordicParams, Preset, RotationParams};
        let core = Cordic::new(CordicParams { rotation: RotationParams { preset: Some(Preset::Paper), ..Default::default() }, ..Default::default() }.resolve().unwrap().0).unwrap();
        let ins = cordic::inputs(&core, 70_000, 3, false).unwrap();
        assert_eq!(cordic::bin(&core, &ins), cordic::file(&core, &ins, 3).render_bin());
        // The widest angles at several counts: the sweep is more than a u64 counts; it
        // saturates, and the file-size limit refuses it by name.
        let widest = golden::cascade::CascadeParams { rotation: golden::cordic::RotationParams { width: Some(32), iterations: Some(33), guard_bits: Some(6), angle_bits: Some(32), ..Default::default() }, modes: Some(vec![1, 17, 33]) };
        let wide = golden::cascade::Cascade::new(widest.resolve().unwrap().0).unwrap();
        assert_eq!(cascade::exhaustive_count(&wide), u64::MAX);
        let e = cascade::count(&wide, 0, true, None).unwrap_err().to_string();
        assert!(e.contains("`exhaustive`") && e.contains("more than 2^64"), "{e}");
        let c32 = golden::cordic::Cordic::new(golden::cordic::CordicParams { rotation: golden::cordic::RotationParams { width: Some(32), iterations: Some(34), guard_bits: Some(6), angle_bits: Some(32), ..Default::default() }, rom_iterations: Some(2), modes: Some(vec![33, 34]), ..Default::default() }.resolve().unwrap().0).unwrap();
        assert_eq!(cordic::exhaustive_count(&c32), u64::MAX);
        for modes in [None, Some(vec![1, 5, 9])] {
            let p = golden::cascade::CascadeParams { rotation: golden::cordic::RotationParams { width: Some(8), ..Default::default() }, modes };
            let cas = golden::cascade::Cascade::new(p.resolve().unwrap().0).unwrap();
            let ins = cascade::inputs(&cas, 3000, 3, false, None).unwrap();
            assert_eq!(cascade::bin(&cas, &ins), cascade::file(&cas, &ins, 3).render_bin());
            // With modes the vectors carry iters, in 1..=N beyond the hard cases.
            assert_eq!(cas.has_iters(), cascade::layout(&cas).fields.iter().any(|(f, _)| f == "iters"));
        }
        // The file: the count word first, then the vectors.
        let layout = Layout { fields: vec![("a".into(), 12), ("b".into(), 9)] };
        let f = VectorFile { core: "cordic".into(), config_hash: "0".into(), seed: 1, layout, vectors: vec![vec![-1, 3], vec![5, -256]] };
        assert_eq!(f.render_bin(), [0x00, 0x00, 0x02, 0x1f, 0xfe, 0x03, 0x00, 0x0b, 0x00]);
    }

    #[test]
    fn round_trip() {
        let layout = Layout { fields: vec![("a".into(), 12), ("b".into(), 4), ("c".into(), 10), ("d".into(), 64), ("e".into(), 60)] };
        let v = VectorFile {
            core: "cordic".into(),
            config_hash: "abc".into(),
            seed: 7,
            layout,
            vectors: vec![vec![-5, 9, 511, i64::MIN, -1], vec![2047, 0, -512, i64::MAX, (1 << 59) - 1]],
        };
        let dir = std::env::temp_dir().join(format!("agr-vec-{}", std::process::id()));
        let p = dir.join("v.hex");
        v.write(&p).unwrap();
        let back = VectorFile::read(&p, &[true, false, true, true, true]).unwrap();
        assert_eq!(back, v);
        let text = std::fs::read_to_string(&p).unwrap();
        // 150 bits: 38 hex digits; the first vector by hand: pad 00, a = fffb (12 bits), b = 1001, c = 01_1111_1111.
        assert_eq!(text.lines().nth(2).unwrap(), format!("{:038x}", 2), "{text}");
        assert_eq!(&text.lines().nth(3).unwrap()[..7], "3fee5ff", "{text}");
        std::fs::remove_dir_all(dir).unwrap();
    }
}

/// How many of `total` items shard `(k, m)` keeps (every m-th from the k-th, 1-based).
fn shard_size(total: u64, shard: Option<(u64, u64)>) -> u64 {
    let (k, m) = shard.unwrap_or((1, 1));
    total / m + u64::from(total % m >= k)
}

/// Hand shard `(k, m)` (every m-th item from the k-th, 1-based) of the hard cases followed by
/// the items `fill` produces in order through the `keep` it is given, to `sink`, one at a
/// time: nothing is held.
fn sharded_each<T>(hard: Vec<T>, shard: Option<(u64, u64)>, fill: impl FnOnce(&mut dyn FnMut(T)), sink: &mut dyn FnMut(T)) {
    let (k, m) = shard.unwrap_or((1, 1));
    let mut index = 0u64;
    let mut keep = |x: T| {
        if index % m == k - 1 {
            sink(x);
        }
        index += 1;
    };
    for x in hard {
        keep(x);
    }
    fill(&mut keep);
}

/// How many vectors shard `shard` of `hard` hard cases and `more` others keeps; more than
/// [`MAX_VECTORS`] is an error naming `count` or, when `exhaustive`, `exhaustive`.
fn file_size(hard: u64, more: u64, exhaustive: bool, shard: Option<(u64, u64)>) -> Result<u64> {
    let max = MAX_VECTORS;
    // A sweep of the widest angles is more than a u64 counts (its count saturates).
    let total = hard.saturating_add(more);
    let kept = shard_size(total, shard);
    if kept > max {
        if exhaustive {
            let (n, m) = if total == u64::MAX { ("more than 2^64".to_string(), "more than 2^64 / MAX".to_string()) } else { (total.to_string(), total.div_ceil(max).to_string()) };
            bail!("invalid parameter `exhaustive`: the sweep of this config has {n} vectors, {kept} in this shard, over {max} per file: use --shard K/M with M >= {m} (or --count)");
        }
        bail!("invalid parameter `count`: {more} vectors, {kept} in this shard, over {max} per file: use a smaller --count or --shard K/M with M >= {}", total.div_ceil(max));
    }
    Ok(kept)
}

/// [`sharded_each`] into memory: `more` is how many items `fill` produces, `exhaustive` says
/// whether they are a whole sweep or a `count` of random items: more than
/// [`MAX_VECTORS`] kept is an error naming that parameter.
fn sharded<T>(hard: Vec<T>, more: u64, exhaustive: bool, shard: Option<(u64, u64)>, fill: impl FnOnce(&mut dyn FnMut(T))) -> Result<Vec<T>> {
    let kept = file_size(hard.len() as u64, more, exhaustive, shard)?;
    let mut v = Vec::with_capacity(kept as usize);
    sharded_each(hard, shard, fill, &mut |x| v.push(x));
    Ok(v)
}
