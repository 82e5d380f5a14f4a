//! The golden-vector file: hex, one vector per line, readable by `$readmemh`.
//!
//! ```text
//! // agr golden vectors: core=cordic config=<hash> count=<n> seed=<s>
//! // fields (msb first): theta[A] phi[A] iters[I] x[W] y[W] z[W]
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
        use golden::cordic::{AdderStyle, Cordic, CordicParams};
        let (cfg, _) = CordicParams { width: Some(4), adder: Some(AdderStyle::Tree), ..Default::default() }.resolve().unwrap();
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
        let e = cordic::sharded_inputs(&core, cordic::MAX_VECTORS + 1, 7, false, None).unwrap_err();
        assert!(e.to_string().contains("`count`"), "{e}");
        // The cascade's vectors shard the same way.
        let cas = golden::cascade::Cascade::new(golden::cascade::CascadeParams { width: Some(4), ..Default::default() }.resolve().unwrap().0).unwrap();
        for exhaustive in [false, true] {
            let all = cascade::inputs(&cas, 1000, 7, exhaustive, None).unwrap();
            for shard in [(1, 1), (1, 3), (3, 3), (2, 7)] {
                assert_eq!(cordic::shard(all.clone(), Some(shard)), cascade::inputs(&cas, 1000, 7, exhaustive, Some(shard)).unwrap(), "cascade, exhaustive {exhaustive}, shard {shard:?}");
            }
        }
        let e = cascade::inputs(&cas, cordic::MAX_VECTORS + 1, 7, false, None).unwrap_err();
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
        use golden::cordic::{Cordic, CordicParams, Preset};
        let core = Cordic::new(CordicParams { preset: Some(Preset::Paper), ..Default::default() }.resolve().unwrap().0).unwrap();
        let ins = cordic::inputs(&core, 70_000, 3, false).unwrap();
        assert_eq!(cordic::bin(&core, &ins), cordic::file(&core, &ins, 3).render_bin());
        let cas = golden::cascade::Cascade::new(golden::cascade::CascadeParams { width: Some(8), ..Default::default() }.resolve().unwrap().0).unwrap();
        let ins = cascade::inputs(&cas, 3000, 3, false, None).unwrap();
        assert_eq!(cascade::bin(&cas, &ins), cascade::file(&cas, &ins, 3).render_bin());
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
/// [`cordic::MAX_VECTORS`] is an error naming `count` or, when `exhaustive`, `exhaustive`.
fn file_size(hard: u64, more: u64, exhaustive: bool, shard: Option<(u64, u64)>) -> Result<u64> {
    let max = cordic::MAX_VECTORS;
    let total = hard + more;
    let kept = shard_size(total, shard);
    if kept > max {
        if exhaustive {
            bail!("invalid parameter `exhaustive`: the sweep of this config has {total} vectors, {kept} in this shard, over {max} per file: use --shard K/M with M >= {} (or --count)", total.div_ceil(max));
        }
        bail!("invalid parameter `count`: {more} vectors, {kept} in this shard, over {max} per file: use a smaller --count or --shard K/M with M >= {}", total.div_ceil(max));
    }
    Ok(kept)
}

/// [`sharded_each`] into memory: `more` is how many items `fill` produces, `exhaustive` says
/// whether they are a whole sweep or a `count` of random items: more than
/// [`cordic::MAX_VECTORS`] kept is an error naming that parameter.
fn sharded<T>(hard: Vec<T>, more: u64, exhaustive: bool, shard: Option<(u64, u64)>, fill: impl FnOnce(&mut dyn FnMut(T))) -> Result<Vec<T>> {
    let kept = file_size(hard.len() as u64, more, exhaustive, shard)?;
    let mut v = Vec::with_capacity(kept as usize);
    sharded_each(hard, shard, fill, &mut |x| v.push(x));
    Ok(v)
}

/// Golden vectors of a CORDIC core: the hard cases, then seeded random vectors (or every
/// input with `exhaustive`), each with the golden model's expected output. `shard = (k, m)`
/// keeps every m-th vector starting at the k-th (1-based), for spreading a sweep over machines.
pub mod cordic {
    use super::{Layout, VectorFile};
    use anyhow::Result;
    use golden::cordic::{cases, Cordic, CordicInput};
    use rand::{Rng, SeedableRng};

    /// Most vectors one file holds (after sharding): 2^28 are over 4 GB of hex (and, for the
    /// callers that hold the inputs, 6.4 GB of memory). A larger sweep is written in shards
    /// (`--shard K/M`).
    pub const MAX_VECTORS: u64 = 1 << 28;

    /// The field layout of a core's vectors.
    pub fn layout(core: &Cordic) -> Layout {
        let c = core.config();
        let (a, i, w) = (c.angle_bits, core.iters_bits(), c.width);
        Layout {
            fields: vec![("theta".into(), a), ("phi".into(), a), ("iters".into(), i), ("x".into(), w), ("y".into(), w), ("z".into(), w)],
        }
    }

    /// Which fields are signed.
    pub const SIGNED: [bool; 6] = [true, true, false, true, true, true];

    /// Number of inputs of an exhaustive sweep: every azimuth, every legal elevation, every iters in R..=N.
    pub fn exhaustive_count(core: &Cordic) -> u64 {
        let c = core.config();
        (1u64 << c.angle_bits) * (2 * core.phi_max_raw() as u64 + 1) * (c.iterations - c.rom_iterations + 1) as u64
    }

    /// The inputs: hard cases then `count` random ones, or the exhaustive sweep.
    pub fn inputs(core: &Cordic, count: u64, seed: u64, exhaustive: bool) -> Result<Vec<CordicInput>> {
        sharded_inputs(core, count, seed, exhaustive, None)
    }

    /// Shard `shard = (k, m)` of [`inputs`] (every m-th vector from the k-th, counting the hard
    /// cases), built without holding the others: the same vectors as `shard(inputs(..))`, in
    /// memory for the shard only. More than [`MAX_VECTORS`] in the shard is an error naming
    /// `count` or `exhaustive`.
    pub fn sharded_inputs(core: &Cordic, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>) -> Result<Vec<CordicInput>> {
        let (hard, more, fill) = source(core, count, seed, exhaustive);
        super::sharded(hard, more, exhaustive, shard, fill)
    }

    /// How many vectors [`sharded_inputs`] gives; more than [`MAX_VECTORS`] is an error naming
    /// `count` or `exhaustive`.
    pub fn count(core: &Cordic, count: u64, exhaustive: bool, shard: Option<(u64, u64)>) -> Result<u64> {
        let (hard, more, _) = source(core, count, 0, exhaustive);
        super::file_size(hard.len() as u64, more, exhaustive, shard)
    }

    /// The inputs of [`sharded_inputs`] one at a time to `sink`, none held.
    pub fn for_each_input(core: &Cordic, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>, sink: &mut dyn FnMut(CordicInput)) {
        let (hard, _, fill) = source(core, count, seed, exhaustive);
        super::sharded_each(hard, shard, fill, sink);
    }

    /// The hard cases, how many inputs follow them, and what produces those.
    fn source(core: &Cordic, count: u64, seed: u64, exhaustive: bool) -> (Vec<CordicInput>, u64, impl FnOnce(&mut dyn FnMut(CordicInput)) + '_) {
        let c = core.config();
        let hard: Vec<CordicInput> = cases::hard_cases(core).into_iter().map(|h| h.input).collect();
        let more = if exhaustive { exhaustive_count(core) } else { count };
        let half = 1i64 << (c.angle_bits - 1);
        let pm = core.phi_max_raw();
        let fill = move |keep: &mut dyn FnMut(CordicInput)| {
            if exhaustive {
                for iters in c.rom_iterations..=c.iterations {
                    for theta in -half..half {
                        for phi in -pm..=pm {
                            keep(CordicInput { theta, phi, iters });
                        }
                    }
                }
            } else {
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                for _ in 0..count {
                    let theta = rng.random_range(-half..half);
                    let phi = rng.random_range(-pm..=pm);
                    let iters = rng.random_range(c.rom_iterations..=c.iterations);
                    keep(CordicInput { theta, phi, iters });
                }
            }
        };
        (hard, more, fill)
    }

    /// Write the vector file of [`sharded_inputs`] to `path` as [`file`] would, streamed: the
    /// inputs are produced, evaluated and written a batch at a time, so memory stays bounded
    /// whatever the count (at most [`MAX_VECTORS`] per file). Returns how many vectors it holds.
    pub fn write_streamed(core: &Cordic, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>, path: &std::path::Path) -> Result<u64> {
        let n = self::count(core, count, exhaustive, shard)?;
        let head = super::Header { core: "cordic".into(), config_hash: core.config().hash(), seed, layout: layout(core) };
        super::write_text_streamed(path, &head, n, |put| {
            let mut batch = Vec::with_capacity(super::BATCH);
            let mut out = Vec::new();
            let mut failed = Ok(());
            let mut flush = |batch: &mut Vec<CordicInput>, put: &mut dyn FnMut(&[i64]) -> Result<()>| {
                core.emulate_batch(batch, &mut out);
                for (i, o) in batch.iter().zip(&out) {
                    if failed.is_ok() {
                        failed = put(&row(i, o));
                    }
                }
                batch.clear();
            };
            for_each_input(core, count, seed, exhaustive, shard, &mut |x| {
                batch.push(x);
                if batch.len() == super::BATCH {
                    flush(&mut batch, put);
                }
            });
            flush(&mut batch, put);
            failed
        })?;
        Ok(n)
    }

    /// Keep shard k of m (1-based).
    pub fn shard<T>(v: Vec<T>, shard: Option<(u64, u64)>) -> Vec<T> {
        match shard {
            None => v,
            Some((k, m)) => v.into_iter().enumerate().filter(|(i, _)| *i as u64 % m == k - 1).map(|(_, x)| x).collect(),
        }
    }

    /// The vector file of given inputs, expected outputs from the golden model.
    pub fn file(core: &Cordic, inputs: &[CordicInput], seed: u64) -> VectorFile {
        let mut out = Vec::new();
        core.emulate_batch(inputs, &mut out);
        let vectors = inputs
            .iter()
            .zip(&out)
            .map(|(i, o)| row(i, o).to_vec())
            .collect();
        VectorFile { core: "cordic".into(), config_hash: core.config().hash(), seed, layout: layout(core), vectors }
    }

    /// [`file`]'s binary form ([`VectorFile::render_bin`]), packed straight from the inputs
    /// and the batch outputs (no per-vector rows: the exhaustive sweeps are tens of millions).
    pub fn bin(core: &Cordic, inputs: &[CordicInput]) -> Vec<u8> {
        let l = layout(core);
        let mut out = Vec::with_capacity((inputs.len() + 1) * l.word_bytes());
        super::count_word(&l, inputs.len(), &mut out);
        let mut res = Vec::new();
        for part in inputs.chunks(1 << 16) {
            core.emulate_batch(part, &mut res);
            for (i, o) in part.iter().zip(&res) {
                l.pack_bytes(&row(i, o), &mut out);
            }
        }
        out
    }

    /// One vector's fields in [`layout`]'s order: the input, then the expected output.
    fn row(i: &CordicInput, o: &[i64; 3]) -> [i64; 6] {
        [i.theta, i.phi, i.iters as i64, o[0], o[1], o[2]]
    }
}

/// Golden vectors of a 2D-CORDIC cascade: its hard cases, then seeded random inputs (or every
/// input with `exhaustive`), each with the golden model's expected output; no iters field.
pub mod cascade {
    use super::{Layout, VectorFile};
    use anyhow::Result;
    use golden::cascade::Cascade;
    use rand::{Rng, SeedableRng};

    /// The field layout of a cascade's vectors.
    pub fn layout(core: &Cascade) -> Layout {
        let c = core.config();
        let (a, w) = (c.angle_bits, c.width);
        Layout { fields: vec![("theta".into(), a), ("phi".into(), a), ("x".into(), w), ("y".into(), w), ("z".into(), w)] }
    }

    /// Which fields are signed.
    pub const SIGNED: [bool; 5] = [true; 5];

    /// Number of inputs of an exhaustive sweep: every azimuth, every legal elevation.
    pub fn exhaustive_count(core: &Cascade) -> u64 {
        (1u64 << core.config().angle_bits) * (2 * core.phi_max_raw() as u64 + 1)
    }

    /// Shard `(k, m)` (every m-th from the k-th, 1-based, counting the hard cases) of the hard
    /// cases then `count` random inputs, or the exhaustive sweep, as (theta, phi).
    pub fn inputs(core: &Cascade, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>) -> Result<Vec<(i64, i64)>> {
        let (hard, more, fill) = source(core, count, seed, exhaustive);
        super::sharded(hard, more, exhaustive, shard, fill)
    }

    /// The hard cases, how many inputs follow them, and what produces those.
    fn source(core: &Cascade, count: u64, seed: u64, exhaustive: bool) -> (Vec<(i64, i64)>, u64, impl FnOnce(&mut dyn FnMut((i64, i64)))) {
        let hard: Vec<(i64, i64)> = core.hard_cases().into_iter().map(|(_, t, p)| (t, p)).collect();
        let more = if exhaustive { exhaustive_count(core) } else { count };
        let half = 1i64 << (core.config().angle_bits - 1);
        let pm = core.phi_max_raw();
        let fill = move |keep: &mut dyn FnMut((i64, i64))| {
            if exhaustive {
                for theta in -half..half {
                    for phi in -pm..=pm {
                        keep((theta, phi));
                    }
                }
            } else {
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                for _ in 0..count {
                    let theta = rng.random_range(-half..half);
                    let phi = rng.random_range(-pm..=pm);
                    keep((theta, phi));
                }
            }
        };
        (hard, more, fill)
    }

    /// How many vectors [`inputs`] gives; more than [`super::cordic::MAX_VECTORS`] is an error
    /// naming `count` or `exhaustive`.
    pub fn count(core: &Cascade, count: u64, exhaustive: bool, shard: Option<(u64, u64)>) -> Result<u64> {
        let (hard, more, _) = source(core, count, 0, exhaustive);
        super::file_size(hard.len() as u64, more, exhaustive, shard)
    }

    /// The inputs of [`inputs`] one at a time to `sink`, none held.
    pub fn for_each_input(core: &Cascade, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>, sink: &mut dyn FnMut((i64, i64))) {
        let (hard, _, fill) = source(core, count, seed, exhaustive);
        super::sharded_each(hard, shard, fill, sink);
    }

    /// Write the vector file of [`inputs`] to `path` as [`file`] would, streamed: memory stays
    /// bounded whatever the count. Returns how many vectors it holds.
    pub fn write_streamed(core: &Cascade, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>, path: &std::path::Path) -> Result<u64> {
        let (hard, more, fill) = source(core, count, seed, exhaustive);
        let n = super::file_size(hard.len() as u64, more, exhaustive, shard)?;
        let head = super::Header { core: "cascade".into(), config_hash: core.config().hash(), seed, layout: layout(core) };
        super::write_text_streamed(path, &head, n, |put| {
            let mut failed = Ok(());
            super::sharded_each(hard, shard, fill, &mut |(t, p)| {
                if failed.is_ok() {
                    failed = put(&row(t, p, &core.emulate(t, p)));
                }
            });
            failed
        })?;
        Ok(n)
    }

    /// The vector file of given inputs, expected outputs from the golden model.
    pub fn file(core: &Cascade, inputs: &[(i64, i64)], seed: u64) -> VectorFile {
        let vectors = inputs
            .iter()
            .map(|&(t, p)| row(t, p, &core.emulate(t, p)).to_vec())
            .collect();
        VectorFile { core: "cascade".into(), config_hash: core.config().hash(), seed, layout: layout(core), vectors }
    }

    /// [`file`]'s binary form, packed straight from the inputs and outputs.
    pub fn bin(core: &Cascade, inputs: &[(i64, i64)]) -> Vec<u8> {
        let l = layout(core);
        let mut out = Vec::with_capacity((inputs.len() + 1) * l.word_bytes());
        super::count_word(&l, inputs.len(), &mut out);
        for &(t, p) in inputs {
            l.pack_bytes(&row(t, p, &core.emulate(t, p)), &mut out);
        }
        out
    }

    /// One vector's fields in [`layout`]'s order: the angles, then the expected output.
    fn row(theta: i64, phi: i64, o: &[i64; 3]) -> [i64; 5] {
        [theta, phi, o[0], o[1], o[2]]
    }
}

/// Golden vectors of a vector interpolator: named hard spans (the seam, the poles, antipodes,
/// identical endpoints, one step, the longest span) then seeded random spans; one line per
/// output vector, the span's inputs repeated on each of its steps.
pub mod vinterp {
    use super::{Layout, VectorFile};
    use anyhow::Result;
    use golden::interp::{reference::from_polar, Interp, Span};
    use rand::{Rng, SeedableRng};

    /// The field layout.
    pub fn layout(it: &Interp) -> Layout {
        let c = &it.config().cordic;
        let (a, s) = (c.angle_bits, it.config().step_bits);
        let w = c.width;
        let f = |n: &str, b: u32| (n.to_string(), b);
        Layout {
            fields: vec![
                f("theta0", a), f("phi0", a), f("dtheta", it.dtheta_bits()), f("dphi", it.dphi_bits()), f("steps", s),
                f("iters", it.cordic().iters_bits()), f("k", s), f("x", w), f("y", w), f("z", w),
            ],
        }
    }

    /// Which fields are signed.
    pub const SIGNED: [bool; 10] = [true, true, true, true, false, false, false, true, true, true];

    /// The named hard spans, at N and at R iterations.
    pub fn hard_spans(it: &Interp) -> Result<Vec<(String, Span, u32)>> {
        let d = |deg: f64| deg.to_radians();
        let p = |v: [f64; 3]| it.to_polar(v);
        let pv = |t: f64, ph: f64| it.to_polar(from_polar(t, ph).to_array());
        let cases: Vec<(&str, golden::interp::Polar, golden::interp::Polar, u32)> = vec![
            ("seam", pv(d(178.0), d(10.0))?, pv(d(-178.0), d(20.0))?, 9),
            ("seam-reverse", pv(d(-179.0), d(-5.0))?, pv(d(179.0), d(5.0))?, 17),
            ("from-north-pole", p([0.0, 0.0, 1.0])?, pv(0.7, 0.1)?, 17),
            ("to-south-pole", pv(-2.0, 0.3)?, p([0.0, 0.0, -1.0])?, 17),
            ("pole-to-pole", p([0.0, 0.0, 1.0])?, p([0.0, 0.0, -1.0])?, 5),
            ("near-pole-opposite", p([0.01, 0.0, 1.0])?, p([-0.01, 1e-6, 1.0])?, 33),
            ("antipodal-equator", p([1.0, 0.0, 0.0])?, p([-1.0, 0.0, 0.0])?, 65),
            ("antipodal", p([0.3, 0.4, 0.5])?, p([-0.3, -0.4, -0.5])?, 100),
            ("identical", pv(0.4, -0.6)?, pv(0.4, -0.6)?, 40),
            ("one-step", pv(1.0, 0.2)?, pv(-1.0, 0.5)?, 1),
            ("longest", p([0.3, 0.4, 0.5])?, p([-0.9, 0.1, -0.2])?, it.max_steps()),
        ];
        let c = &it.config().cordic;
        let mut out = Vec::new();
        for (name, a, b, n) in cases {
            let span = it.setup(a, b, n.min(it.max_steps()))?;
            out.push((format!("{name},iters={}", c.iterations), span, c.iterations));
            out.push((format!("{name},iters={}", c.rom_iterations), span, c.rom_iterations));
        }
        Ok(out)
    }

    /// Hard spans, then `count` random spans (random endpoints, 1 to 64 steps, now and then a
    /// long one; random iters in R..=N).
    pub fn spans(it: &Interp, count: u64, seed: u64) -> Result<Vec<(Span, u32)>> {
        let mut v: Vec<(Span, u32)> = hard_spans(it)?.into_iter().map(|(_, s, i)| (s, i)).collect();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let c = &it.config().cordic;
        let target = v.len() + count as usize;
        while v.len() < target {
            let mut unit = || loop {
                let p = [rng.random_range(-1.0..1.0f64), rng.random_range(-1.0..1.0f64), rng.random_range(-1.0..1.0f64)];
                if p.iter().map(|x| x * x).sum::<f64>() > 1e-4 {
                    break p;
                }
            };
            let (a, b) = (unit(), unit());
            let steps = if rng.random_range(0..50) == 0 { rng.random_range(1..=it.max_steps().min(2000)) } else { rng.random_range(1..=it.max_steps().min(64)) };
            let iters = rng.random_range(c.rom_iterations..=c.iterations);
            v.push((it.setup(it.to_polar(a)?, it.to_polar(b)?, steps)?, iters));
        }
        Ok(v)
    }

    /// Keep shard k of m (1-based) of the spans.
    pub fn shard_spans(v: Vec<(Span, u32)>, shard: Option<(u64, u64)>) -> Vec<(Span, u32)> {
        super::cordic::shard(v, shard)
    }

    /// The lines of some spans, expected outputs from the golden model.
    pub fn file(it: &Interp, spans: &[(Span, u32)], seed: u64) -> VectorFile {
        let mut vectors = Vec::new();
        for (s, iters) in spans {
            for (k, o) in it.emulate_span(s, *iters).iter().enumerate() {
                vectors.push(vec![s.theta0, s.phi0, s.dtheta, s.dphi, s.steps as i64, *iters as i64, k as i64, o[0], o[1], o[2]]);
            }
        }
        VectorFile { core: "vinterp".into(), config_hash: it.config().hash(), seed, layout: layout(it), vectors }
    }
}

/// Golden vectors of the dual bilinear texture filter: the hard beats (every hard quad in
/// bilinear pairs, trilinear with LOD fraction 0, 1 and all-ones), then beats from a real
/// texture sampled over a minified perspective plane, in runs of alternating mode (long runs
/// and single-beat runs, so the testbench switches modes in mid-stream), with now and then a
/// single-pixel bilinear beat and a beat of random texels.
pub mod texture {
    use super::{Layout, VectorFile};
    use anyhow::{Context, Result};
    use golden::texture::cases::hard_beats;
    use golden::texture::stats::{plane_footprints, PlaneView};
    use golden::texture::{Beat, FilterCounters, FilterUnit, Footprint, Quad, Texture};
    use rand::{Rng, SeedableRng};

    /// The field layout: {mode, pair, lod_frac, xf_a, yf_a, T3..T0 of a, xf_b, yf_b, T3..T0 of
    /// b, expected a, expected b}; channel c of a texel at bits [c B, (c + 1) B).
    pub fn layout(unit: &FilterUnit) -> Layout {
        let c = unit.config();
        let (f, cb) = (c.frac_bits, c.channels * c.texel_bits);
        let g = |n: &str, b: u32| (n.to_string(), b);
        let mut fields = vec![g("mode", 1), g("pair", 1), g("lod_frac", f), g("xf_a", f), g("yf_a", f)];
        for i in (0..4).rev() {
            fields.push(g(&format!("a_t{i}"), cb));
        }
        fields.push(g("xf_b", f));
        fields.push(g("yf_b", f));
        for i in (0..4).rev() {
            fields.push(g(&format!("b_t{i}"), cb));
        }
        fields.push(g("expected_a", cb));
        fields.push(g("expected_b", cb));
        Layout { fields }
    }

    /// No field is signed.
    pub const SIGNED: [bool; 17] = [false; 17];

    fn pack(t: &[u16; 4], unit: &FilterUnit) -> i64 {
        let c = unit.config();
        (0..c.channels as usize).fold(0u64, |a, ch| a | ((t[ch] as u64) << (ch as u32 * c.texel_bits))) as i64
    }

    /// The beats: hard ones, then `count` from the texture (converted to the unit's channels
    /// and width) and random quads.
    /// The texture in the unit's format and its footprints on a 320 x 240 perspective plane.
    fn plane(unit: &FilterUnit, tex: &Texture) -> Result<(Texture, Vec<Footprint>)> {
        let c = unit.config();
        let tex = tex.convert(c.channels, c.texel_bits).context("converting the texture to the unit's format")?;
        let view = PlaneView { width: 320, height: 240, ..Default::default() };
        let fps = plane_footprints(&tex, c, &view).context("sampling the texture")?;
        anyhow::ensure!(!fps.is_empty(), "the texture plane has no samples");
        Ok((tex, fps))
    }

    /// The quad of a footprint's (first) level.
    fn level_quad(fp: &Footprint) -> Quad {
        match fp {
            Footprint::Bilinear { quad, .. } => *quad,
            Footprint::Trilinear { a, .. } => *a,
        }
    }

    pub fn beats(unit: &FilterUnit, tex: &Texture, count: u64, seed: u64) -> Result<Vec<Beat>> {
        let c = unit.config();
        let mut out: Vec<Beat> = hard_beats(unit).into_iter().map(|(_, b)| b).collect();
        let (tex, fps) = plane(unit, tex)?;
        let hard = out.len();
        // Named samples of the texture: across the wrap seam (repeat) and at the clamped edge,
        // the last mip level (bilinear, 1 x 1), trilinear into the last level, and the LOD
        // fraction just below the top of a level (all-ones).
        let last = tex.level_count() as f64 - 1.0;
        for wrap in [golden::texture::Wrap::Repeat, golden::texture::Wrap::Clamp] {
            let sampler = golden::texture::Sampler { unit: unit.clone(), filter: golden::texture::Filter::Trilinear, wrap };
            for (s, t, lod) in [(0.0, 0.0, 0.0), (1.0 - 1e-9, 0.5, 0.3), (-0.001, 1.0, 1.7), (0.5, 0.5, last), (0.3, 0.9, last - 0.5), (0.7, 0.2, 2.0 - 1e-9), (0.25, 0.75, 1.0)] {
                let fp = sampler.footprint(&tex, s, t, golden::texture::Lod::Explicit(lod)).context("a named texture sample")?;
                out.push(match fp {
                    Footprint::Bilinear { quad, .. } => Beat::Bilinear { a: quad, b: Some(quad) },
                    Footprint::Trilinear { a, b, frac, .. } => Beat::Trilinear { a, b, frac },
                });
            }
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let random_quad = |rng: &mut rand_chacha::ChaCha8Rng| {
            let mut q = Quad { xf: rng.random_range(0..unit.one()), yf: rng.random_range(0..unit.one()), ..Default::default() };
            for i in 0..4 {
                for ch in 0..c.channels as usize {
                    q.texels[i][ch] = rng.random_range(0..=unit.texel_max());
                }
            }
            q
        };
        let mut pos = rng.random_range(0..fps.len());
        let mut next_fp = |rng: &mut rand_chacha::ChaCha8Rng| {
            pos = (pos + 1 + rng.random_range(0..16usize)) % fps.len();
            fps[pos]
        };
        let target = hard + 14 + count as usize;
        let mut bilinear = true;
        while out.len() < target {
            let run = if rng.random_range(0..4) == 0 { rng.random_range(1..=3) } else { rng.random_range(1..=300) };
            for _ in 0..run {
                if out.len() >= target {
                    break;
                }
                let random = rng.random_range(0..10) == 0;
                let beat = if bilinear {
                    let a = if random { random_quad(&mut rng) } else { level_quad(&next_fp(&mut rng)) };
                    let b = if rng.random_range(0..20) == 0 { None } else { Some(level_quad(&next_fp(&mut rng))) };
                    Beat::Bilinear { a, b }
                } else if random {
                    Beat::Trilinear { a: random_quad(&mut rng), b: random_quad(&mut rng), frac: rng.random_range(0..unit.one()) }
                } else {
                    // A footprint inside the mip range; one outside it is filtered as level l
                    // twice with fraction 0 (what a trilinear-only datapath does).
                    match next_fp(&mut rng) {
                        Footprint::Trilinear { a, b, frac, .. } => Beat::Trilinear { a, b, frac },
                        Footprint::Bilinear { quad, .. } => Beat::Trilinear { a: quad, b: quad, frac: 0 },
                    }
                };
                out.push(beat);
            }
            bilinear = !bilinear;
        }
        Ok(out)
    }

    /// Keep shard k of m (1-based).
    pub fn shard(v: Vec<Beat>, shard: Option<(u64, u64)>) -> Vec<Beat> {
        super::cordic::shard(v, shard)
    }

    /// `count` beats all in one mode from the texture on the perspective plane, for the power
    /// flow: trilinear beats of the footprints inside the mip range (one outside it is level l
    /// twice with fraction 0), or bilinear beats of two pixels each (the DVS mode).
    pub fn beats_in_mode(unit: &FilterUnit, tex: &Texture, count: u64, seed: u64, bilinear: bool) -> Result<Vec<Beat>> {
        let (_, fps) = plane(unit, tex)?;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut pos = rng.random_range(0..fps.len());
        let mut next = |rng: &mut rand_chacha::ChaCha8Rng| {
            pos = (pos + 1 + rng.random_range(0..16usize)) % fps.len();
            fps[pos]
        };
        Ok((0..count)
            .map(|_| {
                if bilinear {
                    Beat::Bilinear { a: level_quad(&next(&mut rng)), b: Some(level_quad(&next(&mut rng))) }
                } else {
                    match next(&mut rng) {
                        Footprint::Trilinear { a, b, frac, .. } => Beat::Trilinear { a, b, frac },
                        Footprint::Bilinear { quad, .. } => Beat::Trilinear { a: quad, b: quad, frac: 0 },
                    }
                }
            })
            .collect())
    }

    /// The beat of one vector line (the inverse of [`file`]); `None` when a field holds what
    /// no beat of this unit writes.
    pub fn beat_of_row(unit: &FilterUnit, row: &[i64]) -> Option<Beat> {
        let c = unit.config();
        if row.len() != SIGNED.len() {
            return None;
        }
        let mask = (1i64 << c.texel_bits) - 1;
        let texels = |v: &[i64]| -> [[u16; 4]; 4] {
            let mut t = [[0u16; 4]; 4];
            for (i, q) in t.iter_mut().enumerate() {
                // The file holds T3..T0.
                let packed = v[3 - i];
                for (ch, x) in q.iter_mut().enumerate().take(c.channels as usize) {
                    *x = ((packed >> (ch as u32 * c.texel_bits)) & mask) as u16;
                }
            }
            t
        };
        let one = unit.one() as i64;
        if [row[2], row[3], row[4], row[9], row[10]].iter().any(|&f| !(0..one).contains(&f)) {
            return None;
        }
        let qa = Quad { texels: texels(&row[5..9]), xf: row[3] as u32, yf: row[4] as u32 };
        let qb = Quad { texels: texels(&row[11..15]), xf: row[9] as u32, yf: row[10] as u32 };
        match (row[0], row[1]) {
            (0, 0) => Some(Beat::Trilinear { a: qa, b: qb, frac: row[2] as u32 }),
            (1, 0) => Some(Beat::Bilinear { a: qa, b: None }),
            (1, 1) => Some(Beat::Bilinear { a: qa, b: Some(qb) }),
            _ => None,
        }
    }

    /// The vector file of some beats, expected outputs from the golden model.
    pub fn file(unit: &FilterUnit, beats: &[Beat], seed: u64) -> VectorFile {
        let mut ctr = FilterCounters::default();
        let vectors = beats
            .iter()
            .map(|beat| {
                let (pa, pb) = beat.emulate(unit, &mut ctr);
                let (mode, pair, frac, qa, qb) = match beat {
                    Beat::Trilinear { a, b, frac } => (0, 0, *frac, *a, *b),
                    Beat::Bilinear { a, b } => (1, b.is_some() as i64, 0, *a, b.unwrap_or_default()),
                };
                let mut v = vec![mode, pair, frac as i64, qa.xf as i64, qa.yf as i64];
                v.extend((0..4).rev().map(|i| pack(&qa.texels[i], unit)));
                v.push(qb.xf as i64);
                v.push(qb.yf as i64);
                v.extend((0..4).rev().map(|i| pack(&qb.texels[i], unit)));
                v.push(pack(&pa, unit));
                v.push(pack(&pb.unwrap_or_default(), unit));
                v
            })
            .collect();
        VectorFile { core: "texture".into(), config_hash: unit.config().hash(), seed, layout: layout(unit), vectors }
    }
}

#[cfg(test)]
mod texture_tests {
    use golden::texture::{Beat, FilterConfig, FilterUnit, Texture, TexturePreset};

    #[test]
    fn vector_lines_give_back_their_beats() {
        for p in [TexturePreset::Paper, TexturePreset::PaperReduced] {
            let unit = FilterUnit::new(FilterConfig::preset(p)).unwrap();
            let data: Vec<u16> = (0..16 * 16 * 4).map(|i| ((i * 53) % 256) as u16).collect();
            let tex = Texture::new(16, 16, 4, 8, data).unwrap();
            let beats = super::texture::beats(&unit, &tex, 300, 5).unwrap();
            let f = super::texture::file(&unit, &beats, 5);
            let back: Vec<Beat> = f.vectors.iter().map(|r| super::texture::beat_of_row(&unit, r).unwrap()).collect();
            // A bilinear beat without a second pixel writes quad b as zeros and reads back None.
            assert_eq!(back, beats);
            let mut bad = f.vectors[0].clone();
            bad[0] = 0;
            bad[1] = 1;
            assert_eq!(super::texture::beat_of_row(&unit, &bad), None, "trilinear mode with a pair");
        }
    }

    #[test]
    fn texture_beats_hold_the_named_samples_and_switch_modes() {
        let unit = FilterUnit::new(FilterConfig::preset(TexturePreset::Paper)).unwrap();
        let data: Vec<u16> = (0..16 * 16).map(|i| ((i * 37) % 256) as u16).collect();
        let tex = Texture::new(16, 16, 1, 8, data).unwrap();
        let beats = super::texture::beats(&unit, &tex, 2000, 3).unwrap();
        let fmax = unit.one() - 1;
        assert!(beats.iter().any(|b| matches!(b, Beat::Trilinear { frac, .. } if *frac == fmax)), "LOD fraction all-ones");
        assert!(beats.iter().any(|b| matches!(b, Beat::Trilinear { frac: 0, .. })), "LOD fraction 0");
        // The 1 x 1 level: four equal texels (the grey value replicated to all channels).
        let top = tex.levels.last().unwrap().data[0];
        assert!(beats.iter().any(|b| matches!(b, Beat::Bilinear { a, .. } if a.texels.iter().all(|t| t[0] == top && t[3] == top))));
        let switches = beats.windows(2).filter(|w| w[0].is_bilinear() != w[1].is_bilinear()).count();
        assert!(switches > 10, "{switches} mode switches");
        assert!(beats.iter().any(|b| matches!(b, Beat::Bilinear { b: None, .. })), "a single-pixel bilinear beat");
    }
}
