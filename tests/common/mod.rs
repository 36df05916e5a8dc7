//! Helpers shared by the dense-engine integration tests: the oracle files, exact
//! comparison, the bases the tests use, and coefficient maps between bases.
// Each test crate uses a different subset of these helpers.
#![allow(dead_code)]

use ga::{Basis, Rational};
use serde::Deserialize;
use std::path::PathBuf;

/// One oracle file (`tests/data/oracle/gPQR.json`).
#[derive(Deserialize, Debug)]
pub struct OracleFile {
    /// `[p, q, r]`.
    pub signature: [usize; 3],
    /// The square of each basis vector, in order `e1 … en`.
    pub squares: Vec<i64>,
    /// The cases.
    pub cases: Vec<Case>,
}

/// One oracle case: a binary op (with `b`) or a unary one.
#[derive(Deserialize, Debug)]
pub struct Case {
    pub op: String,
    pub a_grades: Vec<u32>,
    #[serde(default)]
    pub b_grades: Option<Vec<u32>>,
    pub a: Vec<f64>,
    #[serde(default)]
    pub b: Option<Vec<f64>>,
    pub out: Vec<f64>,
    #[serde(default)]
    pub tolerance: Option<f64>,
}

impl Case {
    /// The second operand of a binary op.
    pub fn b(&self) -> Result<&[f64], String> {
        self.b
            .as_deref()
            .ok_or_else(|| format!("binary op `{}` without `b`", self.op))
    }
}

/// The six oracle files the tests expect, by file stem.
pub const ORACLE_FILES: [&str; 6] = ["g020", "g130", "g200", "g300", "g301", "g410"];

/// The directory holding the oracle copy.
pub fn oracle_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/oracle")
}

/// Reads one oracle file by stem (`"g300"`), panicking with a readable message.
pub fn load_oracle(stem: &str) -> OracleFile {
    let path = oracle_dir().join(format!("{stem}.json"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("{} is not a valid oracle file: {e}", path.display()))
}

/// Exact equality of coefficients: bitwise, except that the two zeros are equal.
pub fn exact_eq(x: f64, y: f64) -> bool {
    x.to_bits() == y.to_bits() || (x == 0.0 && y == 0.0)
}

/// `|x − y| ≤ tol · max(1, |y|)` (false for NaN).
pub fn within(x: f64, y: f64, tol: f64) -> bool {
    (x - y).abs() <= tol * y.abs().max(1.0)
}

/// Compares a result with the expected coefficients: exactly, or with `tolerance`
/// as `|x − y| ≤ tol · max(1, |y|)`.
pub fn compare(got: &[f64], want: &[f64], tolerance: Option<f64>) -> Result<(), String> {
    if got.len() != want.len() {
        return Err(format!(
            "result has {} coefficients, expected {}",
            got.len(),
            want.len()
        ));
    }
    let bad: Vec<usize> = (0..got.len())
        .filter(|&k| match tolerance {
            None => !exact_eq(got[k], want[k]),
            Some(tol) => !within(got[k], want[k], tol),
        })
        .collect();
    if bad.is_empty() {
        return Ok(());
    }
    let shown: Vec<String> = bad
        .iter()
        .take(4)
        .map(|&k| format!("[{k}] got {:?}, want {:?}", got[k], want[k]))
        .collect();
    Err(format!(
        "{} coefficient(s) differ: {}{}",
        bad.len(),
        shown.join(", "),
        if bad.len() > 4 { ", …" } else { "" }
    ))
}

/// Pass/fail counts of one file against one engine, with the first failures.
pub struct Tally {
    pub label: String,
    pub passed: usize,
    pub failed: usize,
    pub skipped: usize,
    pub first_failures: Vec<String>,
}

impl Tally {
    pub fn new(label: impl Into<String>) -> Self {
        Tally {
            label: label.into(),
            passed: 0,
            failed: 0,
            skipped: 0,
            first_failures: Vec::new(),
        }
    }

    /// Records one case's outcome.
    pub fn record(&mut self, index: usize, case: &Case, outcome: Result<(), String>) {
        match outcome {
            Ok(()) => self.passed += 1,
            Err(msg) => {
                self.failed += 1;
                if self.first_failures.len() < 5 {
                    self.first_failures.push(format!(
                        "{} case {index} `{}` (a_grades {:?}, b_grades {:?}): {msg}",
                        self.label, case.op, case.a_grades, case.b_grades
                    ));
                }
            }
        }
    }

    /// Prints the counts to the test's output.
    pub fn report(&self) {
        eprintln!(
            "{}: {} passed, {} failed{}",
            self.label,
            self.passed,
            self.failed,
            if self.skipped > 0 {
                format!(", {} skipped (basis-dependent ops)", self.skipped)
            } else {
                String::new()
            }
        );
    }
}

/// Prints every tally and asserts that none has failures, listing the first ones.
pub fn assert_all_passed(tallies: &[Tally]) {
    for t in tallies {
        t.report();
    }
    let failed: usize = tallies.iter().map(|t| t.failed).sum();
    let passed: usize = tallies.iter().map(|t| t.passed).sum();
    let firsts: Vec<&str> = tallies
        .iter()
        .flat_map(|t| t.first_failures.iter().map(String::as_str))
        .take(12)
        .collect();
    assert!(
        failed == 0,
        "{failed} oracle case(s) failed ({passed} passed); first failures:\n{}",
        firsts.join("\n")
    );
    assert!(passed > 0, "no oracle case ran");
}

/// A small rational as `f64` (exact for the dyadic coefficients of the test bases).
pub fn ratio_f64(r: Rational) -> f64 {
    *r.numer() as f64 / *r.denom() as f64
}

fn q(n: i64, d: i64) -> Rational {
    Rational::new(n, d)
}

/// The conformal null basis over G(4,1,0) in the order `eo, e1, e2, e3, ei` with
/// `eo = (e5 − e4)/2` and `ei = e4 + e5`.
pub fn null_basis() -> Basis {
    let (z, o, h) = (q(0, 1), q(1, 1), q(1, 2));
    Basis::with_change(
        &["e1", "e2", "e3", "e4", "e5"],
        &[1, 1, 1, 1, -1],
        &[
            ("eo", vec![z, z, z, -h, h]),
            ("e1", vec![o, z, z, z, z]),
            ("e2", vec![z, o, z, z, z]),
            ("e3", vec![z, z, o, z, z]),
            ("ei", vec![z, z, z, o, o]),
        ],
    )
    .expect("the conformal null basis")
}

/// Projective G(3,0,1) declared with its degenerate vector first: `e0² = 0`, then
/// `e1, e2, e3` squaring to +1.
pub fn pga_e0_first() -> Basis {
    Basis::orthogonal(&["e0", "e1", "e2", "e3"], &[0, 1, 1, 1]).expect("PGA basis")
}

/// Orthonormal coefficients (over the basis' orthonormal vectors) to coefficients
/// over the declared blades.
pub fn orthonormal_to_declared(basis: &Basis, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; basis.size()];
    for (k, &c) in x.iter().enumerate() {
        if c != 0.0 {
            for &(b, r) in basis.orthonormal_to_blade(k) {
                y[b] += c * ratio_f64(r);
            }
        }
    }
    y
}

/// Coefficients over the declared blades to orthonormal coefficients.
pub fn declared_to_orthonormal(basis: &Basis, y: &[f64]) -> Vec<f64> {
    let mut x = vec![0.0; basis.size()];
    for (b, &c) in y.iter().enumerate() {
        if c != 0.0 {
            for &(k, r) in basis.blade_to_orthonormal(b) {
                x[k] += c * ratio_f64(r);
            }
        }
    }
    x
}

/// Relabels coefficients when vector `i` of basis `from` becomes vector `perm[i]`
/// of basis `to` (same metric, vectors reordered): `e_A` of `from` is the wedge of
/// its vectors in increasing `from` order, re-sorted in `to` order with its sign.
pub fn permute_coefficients(perm: &[usize], x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    for (blade, &c) in x.iter().enumerate() {
        let (mut sign, mut image) = (1.0, 0usize);
        for (i, &p) in perm.iter().enumerate() {
            if blade & (1 << i) != 0 {
                let (s, k) = ga::blade::outer_product(image, 1 << p);
                assert!(
                    s != 0,
                    "a permutation maps distinct vectors to distinct vectors"
                );
                sign *= f64::from(s);
                image = k;
            }
        }
        y[image] = sign * c;
    }
    y
}

/// The inverse permutation.
pub fn invert_permutation(perm: &[usize]) -> Vec<usize> {
    let mut inv = vec![0; perm.len()];
    for (i, &p) in perm.iter().enumerate() {
        inv[p] = i;
    }
    inv
}
