//! Mutations of a seed file: what goes wrong with these formats in the field (a file cut short,
//! a line lost or doubled, a byte flipped, a number replaced by an extreme) and, for the binary
//! formats, the header fields a reader trusts (TIFF tags, counts, offsets, dimensions; the
//! shapefile's lengths and counts).

use proptest::prelude::*;
use proptest::sample::Index;

/// Number tokens put in place of a number: zero and its sign, the ends of f64, NaN and the
/// infinities in the spellings Rust's and JSON's parsers take, integers just past u32, i64 and
/// u64, one past f64's exact integers, and the grids' usual nodata.
pub const EXTREMES: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1",
    "2",
    "0.5",
    "1e308",
    "-1e308",
    "1e-308",
    "1e-320",
    "1e999",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "4294967296",
    "4294967295",
    "9223372036854775808",
    "18446744073709551616",
    "1e19",
    "99999999999999999999999999",
    "9007199254740993",
    "-9999",
    "2.5",
];

/// 32-bit values put into binary header fields: small counts, the edges of u8, u16, i32 and
/// u32.
const WORDS: &[u32] = &[
    0,
    1,
    2,
    3,
    4,
    8,
    16,
    0x7f,
    0x80,
    0xff,
    0x100,
    0x7fff,
    0x8000,
    0xffff,
    0x1_0000,
    0x10_0000,
    0x7fff_ffff,
    0x8000_0000,
    0xffff_fffe,
    0xffff_ffff,
];

/// TIFF tags a GeoTIFF reader trusts: dimensions, sample layout, compression, strips and
/// tiles, and the GeoTIFF and GDAL tags.
const TIFF_TAGS: &[u16] = &[
    256, 257, 258, 259, 262, 273, 277, 278, 279, 284, 317, 322, 323, 324, 325, 339, 33550, 33922,
    34264, 34735, 42113,
];

/// One change to a file.
#[derive(Clone, Debug)]
pub enum Mutation {
    /// Flip one bit of one byte.
    FlipBit(Index, u8),
    /// Set one byte.
    SetByte(Index, u8),
    /// Cut the file at a point.
    Truncate(Index),
    /// Delete a run of bytes.
    DeleteBytes(Index, usize),
    /// Repeat the bytes at a point (deep nesting, long lines, long numbers).
    RepeatBytes(Index, usize, usize),
    /// Delete a line.
    DeleteLine(Index),
    /// Repeat a line in place.
    DuplicateLine(Index, usize),
    /// Copy a line to another place.
    CopyLine(Index, Index),
    /// Replace a number token by one of [`EXTREMES`].
    Number(Index, Index),
    /// Set an aligned 32-bit word (little- or big-endian) to one of the header values.
    Word(Index, Index, bool),
    /// Set a field of an entry of the first TIFF IFD: 0 tag, 1 type, 2 count, 3 value or
    /// offset; with one of the header values (or, for a tag, one of the trusted tags).
    TiffEntry(Index, u8, Index),
    /// Point the first IFD elsewhere.
    TiffIfdOffset(Index),
}

/// Whether a seed is text (lines, numbers) or binary (words, header fields).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// Line-oriented text: TOML, CSV, JSON, ESRI ASCII grid.
    Text,
    /// A binary file: GeoTIFF, shapefile.
    Binary,
}

/// One to three mutations suited to `kind`.
pub fn mutations(kind: Kind) -> BoxedStrategy<Vec<Mutation>> {
    let bytes = prop_oneof![
        (any::<Index>(), 0u8..8).prop_map(|(i, b)| Mutation::FlipBit(i, b)),
        (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::SetByte(i, b)),
        any::<Index>().prop_map(Mutation::Truncate),
        (any::<Index>(), 1usize..64).prop_map(|(i, n)| Mutation::DeleteBytes(i, n)),
        (any::<Index>(), 1usize..5, 1usize..5000)
            .prop_map(|(i, n, t)| Mutation::RepeatBytes(i, n, t)),
    ];
    let one = match kind {
        Kind::Text => prop_oneof![
            3 => bytes,
            2 => any::<Index>().prop_map(Mutation::DeleteLine),
            2 => (any::<Index>(), 1usize..4).prop_map(|(i, n)| Mutation::DuplicateLine(i, n)),
            2 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::CopyLine(a, b)),
            5 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::Number(a, b)),
        ]
        .boxed(),
        Kind::Binary => prop_oneof![
            3 => bytes,
            3 => (any::<Index>(), any::<Index>(), any::<bool>())
                .prop_map(|(a, v, be)| Mutation::Word(a, v, be)),
            6 => (any::<Index>(), 0u8..4, any::<Index>())
                .prop_map(|(e, f, v)| Mutation::TiffEntry(e, f, v)),
            1 => any::<Index>().prop_map(Mutation::TiffIfdOffset),
        ]
        .boxed(),
    };
    proptest::collection::vec(one, 1..=3).boxed()
}

/// `seed` with `muts` applied in turn.
pub fn apply(seed: &[u8], muts: &[Mutation]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for m in muts {
        apply_one(&mut b, m);
    }
    b
}

fn apply_one(b: &mut Vec<u8>, m: &Mutation) {
    let n = b.len();
    match *m {
        _ if n == 0 => {}
        Mutation::FlipBit(i, bit) => b[i.index(n)] ^= 1 << bit,
        Mutation::SetByte(i, v) => b[i.index(n)] = v,
        Mutation::Truncate(i) => b.truncate(i.index(n)),
        Mutation::DeleteBytes(i, len) => {
            let a = i.index(n);
            b.drain(a..(a + len).min(n));
        }
        Mutation::RepeatBytes(i, len, times) => {
            let a = i.index(n);
            let run = b[a..(a + len).min(n)].to_vec();
            let tail = b.split_off(a);
            for _ in 0..times {
                b.extend_from_slice(&run);
            }
            b.extend_from_slice(&tail);
        }
        Mutation::DeleteLine(i) => edit_lines(b, |l| {
            let k = i.index(l.len());
            l.remove(k);
        }),
        Mutation::DuplicateLine(i, times) => edit_lines(b, |l| {
            let k = i.index(l.len());
            for _ in 0..times {
                l.insert(k, l[k].clone());
            }
        }),
        Mutation::CopyLine(from, to) => edit_lines(b, |l| {
            let line = l[from.index(l.len())].clone();
            l.insert(to.index(l.len() + 1), line);
        }),
        Mutation::Number(which, with) => {
            let tokens = number_tokens(b);
            if !tokens.is_empty() {
                let (a, e) = tokens[which.index(tokens.len())];
                let new = EXTREMES[with.index(EXTREMES.len())].as_bytes();
                b.splice(a..e, new.iter().copied());
            }
        }
        Mutation::Word(at, v, big) => {
            let words = n / 4;
            if words > 0 {
                let a = 4 * at.index(words);
                put(b, a, 4, WORDS[v.index(WORDS.len())], big);
            }
        }
        Mutation::TiffEntry(e, field, v) => tiff_entry(b, e, field, v),
        Mutation::TiffIfdOffset(v) => {
            if let Some(big) = tiff_order(b) {
                let to = match v.index(4) {
                    0 => 0,
                    1 => n as u32,
                    2 => n as u32 - 1,
                    _ => WORDS[v.index(WORDS.len())],
                };
                put(b, 4, 4, to, big);
            }
        }
    }
}

/// Applies `f` to the lines of `b` (each keeping its end), if there is at least one.
fn edit_lines(b: &mut Vec<u8>, f: impl FnOnce(&mut Vec<Vec<u8>>)) {
    let mut lines: Vec<Vec<u8>> = b
        .split_inclusive(|&c| c == b'\n')
        .map(<[u8]>::to_vec)
        .collect();
    if !lines.is_empty() {
        f(&mut lines);
        *b = lines.concat();
    }
}

/// The byte ranges of the number tokens of `b`: a run of digits, signs, points and exponent
/// letters that holds a digit and does not continue a word.
fn number_tokens(b: &[u8]) -> Vec<(usize, usize)> {
    let part = |c: u8| c.is_ascii_digit() || matches!(c, b'.' | b'-' | b'+' | b'e' | b'E');
    let mut out = Vec::new();
    let mut k = 0;
    while k < b.len() {
        let starts = (b[k].is_ascii_digit() || matches!(b[k], b'-' | b'+' | b'.'))
            && (k == 0 || !(b[k - 1].is_ascii_alphanumeric() || b[k - 1] == b'_'));
        if !starts {
            k += 1;
            continue;
        }
        let mut e = k;
        while e < b.len() && part(b[e]) {
            e += 1;
        }
        if b[k..e].iter().any(u8::is_ascii_digit) {
            out.push((k, e));
        }
        k = e.max(k + 1);
    }
    out
}

/// Byte order of a TIFF: Some(true) big-endian (`MM`), Some(false) little (`II`), None when
/// `b` is not a TIFF.
fn tiff_order(b: &[u8]) -> Option<bool> {
    match b.get(..4)? {
        [b'I', b'I', 42, 0] => Some(false),
        [b'M', b'M', 0, 42] => Some(true),
        _ => None,
    }
}

fn get(b: &[u8], at: usize, len: usize, big: bool) -> Option<u32> {
    let s = b.get(at..at + len)?;
    Some(s.iter().enumerate().fold(0u32, |acc, (k, &c)| {
        let shift = if big { 8 * (len - 1 - k) } else { 8 * k };
        acc | (u32::from(c) << shift)
    }))
}

fn put(b: &mut [u8], at: usize, len: usize, v: u32, big: bool) {
    if let Some(s) = b.get_mut(at..at + len) {
        for (k, c) in s.iter_mut().enumerate() {
            let shift = if big { 8 * (len - 1 - k) } else { 8 * k };
            *c = (v >> shift) as u8;
        }
    }
}

/// Sets field `field` of entry `e` of the first IFD of a classic TIFF.
fn tiff_entry(b: &mut [u8], e: Index, field: u8, v: Index) {
    let Some(big) = tiff_order(b) else { return };
    let Some(ifd) = get(b, 4, 4, big).map(|o| o as usize) else {
        return;
    };
    let Some(count) = get(b, ifd, 2, big).filter(|&c| c > 0) else {
        return;
    };
    let entry = ifd + 2 + 12 * e.index(count as usize);
    match field {
        0 => put(
            b,
            entry,
            2,
            u32::from(TIFF_TAGS[v.index(TIFF_TAGS.len())]),
            big,
        ),
        1 => put(b, entry + 2, 2, v.index(20) as u32, big),
        2 => put(b, entry + 4, 4, WORDS[v.index(WORDS.len())], big),
        _ => {
            // A SHORT value sits in the first two bytes of the field; a LONG or an offset
            // fills it.
            let short =
                get(b, entry + 2, 2, big) == Some(3) && get(b, entry + 4, 4, big) == Some(1);
            let w = WORDS[v.index(WORDS.len())];
            if short {
                put(b, entry + 8, 2, w.min(0xffff), big);
            } else {
                put(b, entry + 8, 4, w, big);
            }
        }
    }
}
