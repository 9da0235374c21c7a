//! A deterministic, seeded mutator of real input files (the approach of AFL's "havoc" stage:
//! stack a few random edits on a valid seed, Zalewski 2014, `technical_details.txt`), with
//! edits aware of the text formats biped reads: number tokens, lines and columns.
//!
//! Input i of a campaign with seed S is produced by a ChaCha8 stream (S, stream i), so any
//! single input is reproduced from (S, i) alone, whatever the number of threads.

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};

/// Numbers a hostile user would type: overflow, underflow, signed zero, NaN/inf spellings,
/// huge exponents and integers, hex, too many digits.
pub const EXTREMES: [&str; 32] = [
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e309",
    "-1e400",
    "5e-324",
    "1e-320",
    "-0",
    "-0.0",
    "0",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "Infinity",
    "1e18",
    "-1e18",
    "1e10",
    "9223372036854775807",
    "18446744073709551616",
    "0x10",
    "1e999999999",
    "123456789012345678901234567890.5",
    "",
    // Large or tiny but inside the readers' bounds: accepted, so they reach the numerics.
    "999999999",
    "-1e9",
    "1e5",
    "-3e4",
    "1e-300",
    "-1e-12",
    "1e-7",
    "6.25e8",
];

/// The random stream of input `index` of a campaign seeded with `seed`.
pub fn input_rng(seed: u64, index: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    rng
}

fn below(rng: &mut ChaCha8Rng, n: usize) -> usize {
    if n == 0 {
        0
    } else {
        (rng.next_u64() % n as u64) as usize
    }
}

/// Byte ranges of number-like tokens (digits, sign, dot, exponent).
fn number_tokens(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let s = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit() || matches!(b[i], b'.' | b'e' | b'E' | b'-' | b'+'))
            {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of lines (without the newline).
fn lines(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut s = 0;
    for (i, &c) in b.iter().enumerate() {
        if c == b'\n' {
            out.push((s, i));
            s = i + 1;
        }
    }
    if s < b.len() {
        out.push((s, b.len()));
    }
    out
}

fn splice(b: &mut Vec<u8>, (s, e): (usize, usize), with: &[u8]) {
    b.splice(s..e, with.iter().copied());
}

/// One edit; returns its name (for the statistics of a campaign).
pub fn mutate_once(rng: &mut ChaCha8Rng, b: &mut Vec<u8>) -> &'static str {
    let op = below(rng, 14);
    let nums = || number_tokens(b);
    match op {
        0 if !b.is_empty() => {
            let i = below(rng, b.len());
            b[i] ^= 1 << below(rng, 8);
            "bit flip"
        }
        1 if !b.is_empty() => {
            let i = below(rng, b.len());
            b[i] = (rng.next_u32() & 0xff) as u8;
            "byte set"
        }
        2..=4 => {
            let t = nums();
            if t.is_empty() {
                return "no number";
            }
            let r = t[below(rng, t.len())];
            let x = EXTREMES[below(rng, EXTREMES.len())];
            splice(b, r, x.as_bytes());
            "extreme number"
        }
        5 => {
            let t = nums();
            if t.len() < 2 {
                return "no number";
            }
            let (x, y) = (t[below(rng, t.len())], t[below(rng, t.len())]);
            let (x, y) = if x.0 <= y.0 { (x, y) } else { (y, x) };
            if x.1 > y.0 {
                return "overlap";
            }
            let (tx, ty) = (b[x.0..x.1].to_vec(), b[y.0..y.1].to_vec());
            splice(b, y, &tx);
            splice(b, x, &ty);
            "token swap"
        }
        6 => {
            let l = lines(b);
            if l.len() < 2 {
                return "few lines";
            }
            let (x, y) = (l[below(rng, l.len())], l[below(rng, l.len())]);
            let (x, y) = if x.0 <= y.0 { (x, y) } else { (y, x) };
            if x == y {
                return "same line";
            }
            let (tx, ty) = (b[x.0..x.1].to_vec(), b[y.0..y.1].to_vec());
            splice(b, y, &tx);
            splice(b, x, &ty);
            "line swap (non-monotonic time)"
        }
        7 => {
            let l = lines(b);
            if l.is_empty() {
                return "no line";
            }
            let x = l[below(rng, l.len())];
            let mut t = b[x.0..x.1].to_vec();
            t.push(b'\n');
            b.splice(x.0..x.0, t);
            "line duplicate"
        }
        8 => {
            let l = lines(b);
            if l.is_empty() {
                return "no line";
            }
            let x = l[below(rng, l.len())];
            let end = (x.1 + 1).min(b.len());
            b.drain(x.0..end);
            "line delete"
        }
        9 => {
            let n = below(rng, b.len() + 1);
            b.truncate(n);
            "truncate"
        }
        10 => {
            // A very long line: one token repeated (tab- or comma-separated).
            let l = lines(b);
            let at = l.get(below(rng, l.len().max(1))).map_or(0, |x| x.1);
            let sep = if below(rng, 2) == 0 { "\t" } else { "," };
            let tok = EXTREMES[below(rng, EXTREMES.len())];
            let long: String =
                std::iter::repeat_n(format!("{sep}{tok}"), 1 + below(rng, 20_000)).collect();
            b.splice(at..at, long.into_bytes());
            "very long line"
        }
        11 => {
            // Duplicate a column: repeat the k-th whitespace field of every line.
            let k = below(rng, 8);
            let text = String::from_utf8_lossy(b).into_owned();
            let mut out = String::with_capacity(text.len() * 2);
            for line in text.split_inclusive('\n') {
                let (body, nl) = line.strip_suffix('\n').map_or((line, ""), |s| (s, "\n"));
                let cells: Vec<&str> = body.split('\t').collect();
                if cells.len() > k {
                    let mut c = cells.clone();
                    c.insert(k, cells[k]);
                    out.push_str(&c.join("\t"));
                } else {
                    out.push_str(body);
                }
                out.push_str(nl);
            }
            *b = out.into_bytes();
            "column duplicate"
        }
        12 if !b.is_empty() => {
            // Delete or duplicate a random byte range.
            let s = below(rng, b.len());
            let e = (s + 1 + below(rng, 64)).min(b.len());
            if below(rng, 2) == 0 {
                b.drain(s..e);
                "range delete"
            } else {
                let t = b[s..e].to_vec();
                b.splice(s..s, t);
                "range duplicate"
            }
        }
        _ => {
            // Insert a structural character.
            const CH: &[u8] = b"{}[]\",:<>/=\t\n -.eE#";
            let i = below(rng, b.len() + 1);
            b.insert(i, CH[below(rng, CH.len())]);
            "structural insert"
        }
    }
}

/// A mutated copy of `seed`: 1 to 4 stacked edits drawn from `rng`.
pub fn mutate(rng: &mut ChaCha8Rng, seed: &[u8]) -> Vec<u8> {
    let mut b = seed.to_vec();
    // Half the inputs carry a single edit (most of them still parse and reach the numerics),
    // the others two to four.
    let n = if below(rng, 2) == 0 {
        1
    } else {
        2 + below(rng, 3)
    };
    for _ in 0..n {
        mutate_once(rng, &mut b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_and_index_give_the_same_input() {
        let seed = b"time\tq\n0\t1.5\n0.1\t2.5\n";
        for i in 0..50 {
            let a = mutate(&mut input_rng(3, i), seed);
            let b = mutate(&mut input_rng(3, i), seed);
            assert_eq!(a, b);
        }
        let differ = (0..50)
            .filter(|&i| mutate(&mut input_rng(3, i), seed) != mutate(&mut input_rng(4, i), seed))
            .count();
        assert!(differ > 40, "{differ}");
    }

    #[test]
    fn number_tokens_are_found() {
        let t = number_tokens(b"a 1.5e-3 -2 x9");
        assert_eq!(t, vec![(2, 8), (9, 11), (13, 14)]);
    }
}
