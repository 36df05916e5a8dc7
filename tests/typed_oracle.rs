//! The typed code against the oracle (`tests/data/oracle/*.json`, computed by an
//! independent library): each case whose operands' grades are those of a declared
//! type is run on typed values — the product through its trait, the sandwich as the
//! typed `a * b * a.reverse()` (and the generated `sandwich` for versor types), the
//! unary operations through the generated methods — and compared with the oracle's
//! `out` exactly (`inverse` within the case's tolerance).
//!
//! The algebras are declared with `basis = (p, q, r)`, the oracle's own basis and
//! order (the regressive product and the complement depend on it), with one type per
//! grade combination the files use: `G0` (scalar), `G1`, `G2`, …, `G02` (even), `G13`
//! (odd), `G024`, `Full`. Some of them are `#[simd]` (lanes; see `docs/conventions.md`),
//! so that the oracle checks the SIMD kernels too: in G(3,0,0) `G1` (padded), `G02`,
//! `G13` and `Full`; in G(3,0,1) `G1`, `G3`, `G13` and `G024`; in G(4,1,0) `G1`, `G13`
//! and `G024`.

#[macro_use]
mod typed_common;

use ga::{
    Commutator, FatDot, Geometric, LeftContraction, Outer, Product, Regressive, RightContraction,
    ScalarProduct,
};
use serde_json::Value as Json;
use std::collections::BTreeSet;
use std::str::FromStr;
use typed_common::*;

ga::algebra! {
    pub mod g300 {
        basis = (3, 0, 0);
        types {
            G0 = [1];
            #[simd] #[versor] G1 = [e1, e2, e3];
            G2 = [e12, e13, e23];
            G3 = [e123];
            #[simd] #[versor] G02 = [1, e12, e13, e23];
            #[simd] #[versor] G13 = [e1, e2, e3, e123];
            #[simd] Full = [1, e1, e2, e3, e12, e13, e23, e123];
        }
    }
}

ga::algebra! {
    pub mod g200 {
        basis = (2, 0, 0);
        types {
            #[versor] G0 = [1];
            #[versor] G1 = [e1, e2];
            #[versor] G2 = [e12];
            #[versor] G02 = [1, e12];
            Full = [1, e1, e2, e12];
        }
    }
}

ga::algebra! {
    pub mod g020 {
        basis = (0, 2, 0);
        types {
            #[versor] G0 = [1];
            #[versor] G1 = [e1, e2];
            #[versor] G2 = [e12];
            #[versor] G02 = [1, e12];
            Full = [1, e1, e2, e12];
        }
    }
}

ga::algebra! {
    pub mod g301 {
        basis = (3, 0, 1);
        types {
            G0 = [1];
            #[simd] G1 = [e1, e2, e3, e4];
            G2 = [e12, e13, e14, e23, e24, e34];
            #[simd] G3 = [e123, e124, e134, e234];
            G4 = [e1234];
            G02 = [1, e12, e13, e14, e23, e24, e34];
            #[simd] G13 = [e1, e2, e3, e4, e123, e124, e134, e234];
            #[simd] #[versor] G024 = [1, e12, e13, e14, e23, e24, e34, e1234];
            Full = [1, e1, e2, e3, e4, e12, e13, e14, e23, e24, e34, e123, e124, e134, e234, e1234];
        }
    }
}

ga::algebra! {
    pub mod g130 {
        basis = (1, 3, 0);
        types {
            G0 = [1];
            #[versor] G1 = [e1, e2, e3, e4];
            G2 = [e12, e13, e14, e23, e24, e34];
            G3 = [e123, e124, e134, e234];
            G4 = [e1234];
            #[versor] G02 = [1, e12, e13, e14, e23, e24, e34];
            #[versor] G13 = [e1, e2, e3, e4, e123, e124, e134, e234];
            #[versor] G024 = [1, e12, e13, e14, e23, e24, e34, e1234];
            Full = [1, e1, e2, e3, e4, e12, e13, e14, e23, e24, e34, e123, e124, e134, e234, e1234];
        }
    }
}

ga::algebra! {
    pub mod g410 {
        basis = (4, 1, 0);
        types {
            G0 = [1];
            #[simd] #[versor] G1 = [e1, e2, e3, e4, e5];
            G2 = [e12, e13, e14, e15, e23, e24, e25, e34, e35, e45];
            G3 = [e123, e124, e125, e134, e135, e145, e234, e235, e245, e345];
            G4 = [e1234, e1235, e1245, e1345, e2345];
            G5 = [e12345];
            #[versor] G02 = [1, e12, e13, e14, e15, e23, e24, e25, e34, e35, e45];
            #[simd] #[versor] G13 = [e1, e2, e3, e4, e5, e123, e124, e125, e134, e135, e145, e234, e235, e245, e345];
            #[simd] #[versor] G024 = [1, e12, e13, e14, e15, e23, e24, e25, e34, e35, e45, e1234, e1235, e1245, e1345, e2345];
            Full = [1, e1, e2, e3, e4, e5, e12, e13, e14, e15, e23, e24, e25, e34, e35, e45,
                    e123, e124, e125, e134, e135, e145, e234, e235, e245, e345,
                    e1234, e1235, e1245, e1345, e2345, e12345];
        }
    }
}

typed_impls!(g300; G0, G1, G2, G3, G02, G13, Full);
typed_impls!(g200; G0, G1, G2, G02, Full);
typed_impls!(g020; G0, G1, G2, G02, Full);
typed_impls!(g301; G0, G1, G2, G3, G4, G02, G13, G024, Full);
typed_impls!(g130; G0, G1, G2, G3, G4, G02, G13, G024, Full);
typed_impls!(g410; G0, G1, G2, G3, G4, G5, G02, G13, G024, Full);
versor_impls!(g300; G1, G02, G13);
versor_impls!(g200; G0, G1, G2, G02);
versor_impls!(g020; G0, G1, G2, G02);
versor_impls!(g301; G024);
versor_impls!(g130; G1, G02, G13, G024);
versor_impls!(g410; G1, G02, G13, G024);
sandwich_impls!(g300; [G1, G02, G13]; [G0, G1, G2, G3, G02, G13, Full]);
sandwich_impls!(g200; [G0, G1, G2, G02]; [G0, G1, G2, G02, Full]);
sandwich_impls!(g020; [G0, G1, G2, G02]; [G0, G1, G2, G02, Full]);
sandwich_impls!(g301; [G024]; [G0, G1, G2, G3, G4, G02, G13, G024, Full]);
sandwich_impls!(g130; [G1, G02, G13, G024]; [G0, G1, G2, G3, G4, G02, G13, G024, Full]);
sandwich_impls!(g410; [G1, G02, G13, G024]; [G0, G1, G2, G3, G4, G5, G02, G13, G024, Full]);

// ---------------------------------------------------------------------------------
// Cases
// ---------------------------------------------------------------------------------

/// One oracle case.
struct Case {
    op: String,
    a_grades: BTreeSet<u32>,
    b_grades: Option<BTreeSet<u32>>,
    a: Vec<f64>,
    b: Option<Vec<f64>>,
    out: Vec<f64>,
    tolerance: Option<f64>,
}

fn load(stem: &str) -> (usize, Vec<Case>) {
    let path = format!(
        "{}/tests/data/oracle/{stem}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let json: Json = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
    let sig: Vec<usize> = json["signature"]
        .as_array()
        .expect("signature")
        .iter()
        .map(|x| x.as_u64().expect("count") as usize)
        .collect();
    let nums = |v: &Json| -> Vec<f64> {
        v.as_array()
            .expect("array")
            .iter()
            .map(|x| x.as_f64().expect("number"))
            .collect()
    };
    let grades = |v: &Json| -> BTreeSet<u32> {
        v.as_array()
            .expect("grades")
            .iter()
            .map(|x| x.as_u64().expect("grade") as u32)
            .collect()
    };
    let cases = json["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .map(|c| Case {
            op: c["op"].as_str().expect("op").to_string(),
            a_grades: grades(&c["a_grades"]),
            b_grades: c.get("b_grades").filter(|v| !v.is_null()).map(&grades),
            a: nums(&c["a"]),
            b: c.get("b").filter(|v| !v.is_null()).map(&nums),
            out: nums(&c["out"]),
            tolerance: c.get("tolerance").and_then(Json::as_f64),
        })
        .collect();
    (sig.iter().sum(), cases)
}

/// Exact equality, the two zeros equal.
fn same(got: &[f64], want: &[f64], tol: Option<f64>) -> Result<(), String> {
    let bad: Vec<String> = got
        .iter()
        .zip(want)
        .enumerate()
        .filter(|(_, (g, w))| match tol {
            None => g != w,
            Some(t) => (*g - *w).abs() > t * w.abs().max(1.0),
        })
        .take(3)
        .map(|(k, (g, w))| format!("[{k}] {g} vs {w}"))
        .collect();
    if got.len() != want.len() {
        return Err(format!("{} coefficients, want {}", got.len(), want.len()));
    }
    if bad.is_empty() {
        Ok(())
    } else {
        Err(bad.join(", "))
    }
}

/// A typed value from an oracle array: the projection, checked to drop nothing.
fn typed<D: DenseMv<S = f64>, A: Typed<D>>(c: &[f64]) -> Result<A, String> {
    let d = D::from_slice(c);
    let a = A::project(d);
    if a.into_dense() != d {
        return Err(format!("input does not fit {}", A::type_name()));
    }
    Ok(a)
}

/// Any of the eight products between typed values, by name.
trait ByProduct<B, D> {
    fn by_product(self, op: Product, b: B) -> D;
}

impl<A, B, D> ByProduct<B, D> for A
where
    D: DenseMv,
    A: Geometric<B>
        + Outer<B>
        + LeftContraction<B>
        + RightContraction<B>
        + ScalarProduct<B>
        + FatDot<B>
        + Commutator<B>
        + Regressive<B>,
    <A as Geometric<B>>::Output: Value<D>,
    <A as Outer<B>>::Output: Value<D>,
    <A as LeftContraction<B>>::Output: Value<D>,
    <A as RightContraction<B>>::Output: Value<D>,
    <A as ScalarProduct<B>>::Output: Value<D>,
    <A as FatDot<B>>::Output: Value<D>,
    <A as Commutator<B>>::Output: Value<D>,
    <A as Regressive<B>>::Output: Value<D>,
{
    fn by_product(self, op: Product, b: B) -> D {
        match op {
            Product::Geometric => self.geometric(b).into_dense(),
            Product::Outer => self.outer(b).into_dense(),
            Product::LeftContraction => self.left_contraction(b).into_dense(),
            Product::RightContraction => self.right_contraction(b).into_dense(),
            Product::Scalar => self.scalar_product(b).into_dense(),
            Product::FatDot => self.fat_dot(b).into_dense(),
            Product::Commutator => self.commutator(b).into_dense(),
            Product::Regressive => self.regressive(b).into_dense(),
        }
    }
}

/// The full sandwich of versor types, found at compile time (autoref specialisation).
struct SandwichProbe<D, A, B>(std::marker::PhantomData<(D, A, B)>);
type SandwichFn<D, A, B> = fn(A, B) -> D;
trait HasSandwich<D, A, B> {
    fn get(&self) -> Option<SandwichFn<D, A, B>>;
}
impl<D: DenseMv, A: FullSandwich<B, D>, B> HasSandwich<D, A, B> for SandwichProbe<D, A, B> {
    fn get(&self) -> Option<SandwichFn<D, A, B>> {
        Some(|a, b| a.full_sandwich(b))
    }
}
trait NoSandwich<D, A, B> {
    fn get(&self) -> Option<SandwichFn<D, A, B>> {
        None
    }
}
impl<D, A, B> NoSandwich<D, A, B> for &SandwichProbe<D, A, B> {}

/// The inverse of versor types, found at compile time.
struct InverseProbe<D, A>(std::marker::PhantomData<(D, A)>);
type InverseFn<A> = fn(A) -> Option<A>;
trait HasInverse<D, A> {
    fn get(&self) -> Option<InverseFn<A>>;
}
impl<D: DenseMv, A: Versor<D>> HasInverse<D, A> for InverseProbe<D, A> {
    fn get(&self) -> Option<InverseFn<A>> {
        Some(|a| a.inverse_of())
    }
}
trait NoInverse<D, A> {
    fn get(&self) -> Option<InverseFn<A>> {
        None
    }
}
impl<D, A> NoInverse<D, A> for &InverseProbe<D, A> {}

/// What happened to one case.
enum Outcome {
    Passed,
    /// The op has no typed counterpart for these types (the case is not counted).
    NotTyped,
}

/// A binary case on types `A`, `B`.
fn binary<D, A, B>(case: &Case, sandwich: Option<SandwichFn<D, A, B>>) -> Result<Outcome, String>
where
    D: DenseMv<S = f64>,
    A: Typed<D> + ByProduct<B, D> + Geometric<B>,
    B: Typed<D>,
    <A as Geometric<B>>::Output: Geometric<A>,
    <<A as Geometric<B>>::Output as Geometric<A>>::Output: Value<D>,
{
    let a: A = typed(&case.a)?;
    let b: B = typed(case.b.as_deref().ok_or("no b")?)?;
    let got = if case.op == "sandwich" {
        // The typed route: a * b * ã, each product typed.
        let full = a.geometric(b).geometric(a.rev()).into_dense();
        same(full.coeffs(), &case.out, None).map_err(|e| format!("a * b * ã: {e}"))?;
        match sandwich {
            Some(f) => f(a, b),
            None => return Ok(Outcome::Passed),
        }
    } else {
        let op = Product::from_str(&case.op).map_err(|e| e.to_string())?;
        a.by_product(op, b)
    };
    same(got.coeffs(), &case.out, None).map(|()| Outcome::Passed)
}

/// A unary case on type `A`.
fn unary<D, A>(case: &Case, inverse: Option<InverseFn<A>>) -> Result<Outcome, String>
where
    D: DenseMv<S = f64>,
    A: Typed<D>,
{
    let a: A = typed(&case.a)?;
    let got = match case.op.as_str() {
        "reverse" => a.rev().into_dense(),
        "involute" => a.inv().into_dense(),
        "conjugate" => a.conj().into_dense(),
        "right_complement" => {
            let (c, _) = a.complement();
            let not = a.not_dense();
            same(not.coeffs(), &case.out, None).map_err(|e| format!("!a: {e}"))?;
            c
        }
        "inverse" => match inverse {
            Some(f) => {
                let inv = f(a).ok_or("no inverse")?;
                return same(inv.into_dense().coeffs(), &case.out, case.tolerance)
                    .map(|()| Outcome::Passed);
            }
            None => return Ok(Outcome::NotTyped),
        },
        op => return Err(format!("unknown unary op {op}")),
    };
    same(got.coeffs(), &case.out, None).map(|()| Outcome::Passed)
}

type BinaryFn = fn(&Case) -> Result<Outcome, String>;

/// The table of [`binary`] for every ordered pair of the listed types.
macro_rules! binary_table {
    ($m:ident; [$($a:ident),+]; $all:tt) => {
        vec![$( binary_table!(@row $m; $a; $all) ),+]
    };
    (@row $m:ident; $a:ident; [$($b:ident),+]) => {
        vec![$(
            (|c: &Case| {
                let s = (&SandwichProbe::<$m::Dense, $m::$a, $m::$b>(std::marker::PhantomData)).get();
                binary::<$m::Dense, $m::$a, $m::$b>(c, s)
            }) as BinaryFn
        ),+]
    };
}

/// The table of [`unary`] for each listed type.
macro_rules! unary_table {
    ($m:ident; $($a:ident),+) => {
        vec![$(
            (|c: &Case| {
                let i = (&InverseProbe::<$m::Dense, $m::$a>(std::marker::PhantomData)).get();
                unary::<$m::Dense, $m::$a>(c, i)
            }) as BinaryFn
        ),+]
    };
}

/// The grades of each declared type.
macro_rules! grade_table {
    ($m:ident; $($a:ident),+) => {
        vec![$(
            <$m::$a as Value<$m::Dense>>::masks()
                .into_iter()
                .map(|k| k.count_ones())
                .collect::<BTreeSet<u32>>()
        ),+]
    };
}

/// Runs every case of a file that fits the declared types; returns (checked, total).
fn run(
    stem: &str,
    grades: &[BTreeSet<u32>],
    binaries: &[Vec<BinaryFn>],
    unaries: &[BinaryFn],
) -> (usize, usize) {
    let (dim, cases) = load(stem);
    let find = |g: &BTreeSet<u32>| {
        let g: BTreeSet<u32> = g.iter().copied().filter(|&k| k as usize <= dim).collect();
        grades.iter().position(|t| *t == g)
    };
    let (mut checked, mut failures) = (0, Vec::new());
    for (i, case) in cases.iter().enumerate() {
        let Some(ia) = find(&case.a_grades) else {
            continue;
        };
        let result = match &case.b_grades {
            Some(bg) => match find(bg) {
                Some(ib) => binaries[ia][ib](case),
                None => continue,
            },
            None => unaries[ia](case),
        };
        match result {
            Ok(Outcome::Passed) => checked += 1,
            Ok(Outcome::NotTyped) => {}
            Err(e) => failures.push(format!(
                "{stem} case {i} {} {:?} {:?}: {e}",
                case.op, case.a_grades, case.b_grades
            )),
        }
    }
    eprintln!(
        "{stem}: {checked} of {} cases checked on typed values, {} failed",
        cases.len(),
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures[..failures.len().min(10)].join("\n")
    );
    (checked, cases.len())
}

macro_rules! oracle_test {
    ($name:ident, $m:ident, $stem:literal, $min:expr; $($t:ident),+) => {
        #[test]
        fn $name() {
            let grades = grade_table!($m; $($t),+);
            let binaries = binary_table!($m; [$($t),+]; [$($t),+]);
            let unaries = unary_table!($m; $($t),+);
            let (checked, total) = run($stem, &grades, &binaries, &unaries);
            // Every case fits a declared type; only inverses of types not declared
            // `#[versor]` are left out.
            assert!(
                checked >= total * $min / 100,
                "only {checked} of {total} cases checked"
            );
        }
    };
}

oracle_test!(oracle_g300, g300, "g300", 98; G0, G1, G2, G3, G02, G13, Full);
oracle_test!(oracle_g200, g200, "g200", 99; G0, G1, G2, G02, Full);
oracle_test!(oracle_g020, g020, "g020", 99; G0, G1, G2, G02, Full);
oracle_test!(oracle_g301, g301, "g301", 99; G0, G1, G2, G3, G4, G02, G13, G024, Full);
oracle_test!(oracle_g130, g130, "g130", 99; G0, G1, G2, G3, G4, G02, G13, G024, Full);
oracle_test!(oracle_g410, g410, "g410", 99; G0, G1, G2, G3, G4, G5, G02, G13, G024, Full);
