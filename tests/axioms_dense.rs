//! Property tests of the dense engines ([`DynAlgebra`] and the compile-time
//! [`Multivector`]) in orthogonal, degenerate, mixed and non-orthogonal bases.
//!
//! Inputs are small integers (−3…3), so every product is exact in f64 (the null
//! basis only brings dyadic coefficients) and results are compared with `==`; only
//! the versor inverse uses a tolerance. Each property runs 64 random cases in each
//! algebra of [`algebras`].

mod common;

use common::{compare, null_basis, pga_e0_first, ratio_f64};
use ga::{blade, Algebra, Basis, DynAlgebra, Multivector, Product, Signature, Unary};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::fmt::Debug;
use std::sync::OnceLock;

const CASES: u32 = 64;

/// A check of `DynAlgebra` against the compile-time multivector on some inputs.
type Check2 = fn(&DynAlgebra, &[f64], &[f64]) -> Result<(), String>;

/// Checks against the compile-time multivector of the same algebra.
#[derive(Clone, Copy)]
struct DenseHooks {
    /// Every product, unary op and the sandwich agree exactly on `(a, b)`.
    agrees: Check2,
    /// The versor inverses agree (to rounding) on a versor.
    inverse: fn(&DynAlgebra, &[f64]) -> Result<(), String>,
}

struct Alg {
    name: &'static str,
    alg: DynAlgebra,
    /// `metric[i][j] = e_i · e_j` from [`Basis::metric`].
    metric: Vec<Vec<f64>>,
    dense: Option<DenseHooks>,
}

impl Alg {
    fn new(name: &'static str, basis: Basis, dense: Option<DenseHooks>) -> Alg {
        let n = basis.dim();
        let metric = (0..n)
            .map(|i| (0..n).map(|j| ratio_f64(basis.metric(i, j))).collect())
            .collect();
        Alg {
            name,
            alg: DynAlgebra::new(basis),
            metric,
            dense,
        }
    }
    fn n(&self) -> usize {
        self.alg.dim()
    }
    fn size(&self) -> usize {
        self.alg.size()
    }
    fn p(&self, op: Product, a: &[f64], b: &[f64]) -> Vec<f64> {
        self.alg.product(op, a, b)
    }
    fn gp(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        self.p(Product::Geometric, a, b)
    }
    fn u(&self, op: Unary, a: &[f64]) -> Vec<f64> {
        self.alg.unary(op, a)
    }
    fn scalar(&self, s: f64) -> Vec<f64> {
        let mut v = vec![0.0; self.size()];
        v[0] = s;
        v
    }
    /// The bilinear form of two vectors given by their `n` components.
    fn dot(&self, u: &[f64], v: &[f64]) -> f64 {
        let mut s = 0.0;
        for (i, ui) in u.iter().enumerate() {
            for (j, vj) in v.iter().enumerate() {
                s += ui * vj * self.metric[i][j];
            }
        }
        s
    }
    /// A vector's `n` components as a multivector.
    fn vector(&self, v: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.size()];
        for (i, c) in v.iter().enumerate() {
            x[1 << i] = *c;
        }
        x
    }
    fn has_non_null_vectors(&self) -> bool {
        self.metric.iter().flatten().any(|&g| g != 0.0)
    }
}

fn dense_hooks<A: Algebra, const N: usize>() -> Option<DenseHooks> {
    Some(DenseHooks {
        agrees: dense_agrees::<A, N>,
        inverse: dense_inverse::<A, N>,
    })
}

/// PGA declared as `e0, e1, e2, e3` with `e0² = 0`, as a compile-time algebra.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct PgaE0;

impl Algebra for PgaE0 {
    const DIM: usize = 4;
    fn square(i: usize) -> i8 {
        if i == 0 {
            0
        } else {
            1
        }
    }
    fn name(i: usize) -> &'static str {
        ["e0", "e1", "e2", "e3"][i]
    }
}

/// The conformal null basis `eo, e1, e2, e3, ei` as a compile-time algebra with a
/// packed product table (the form `algebra!` generates for a non-orthogonal basis),
/// computed here by a `const fn` from the basis change alone, independently of
/// `ga::Basis`; [`null_cga_table_matches_the_engine`] checks it against the engine.
mod null_cga {
    use ga::blade::{outer_product, reorder_sign};
    use ga::dense::pack_term;
    use ga::Algebra;

    /// The orthonormal squares, `e1 … e5`.
    const SQUARES: [i64; 5] = [1, 1, 1, 1, -1];
    /// Twice declared vector `i` over `e1 … e5`: `eo = (e5 − e4)/2`, `ei = e4 + e5`.
    const CHANGE2: [[i64; 5]; 5] = [
        [0, 0, 0, -1, 1],
        [2, 0, 0, 0, 0],
        [0, 2, 0, 0, 0],
        [0, 0, 2, 0, 0],
        [0, 0, 0, 2, 2],
    ];
    /// Twice orthonormal vector `j` over `eo, e1, e2, e3, ei`: `e4 = ei/2 − eo`,
    /// `e5 = ei/2 + eo`.
    const INVERSE2: [[i64; 5]; 5] = [
        [0, 2, 0, 0, 0],
        [0, 0, 2, 0, 0],
        [0, 0, 0, 2, 0],
        [-2, 0, 0, 0, 1],
        [2, 0, 0, 0, 1],
    ];
    /// Denominator of the blade maps.
    const D: i64 = 32;

    /// Row `b`: blade `b` as the wedge of the rows (halved) of `m2`, over the other
    /// basis, times `D`.
    const fn blade_maps(m2: &[[i64; 5]; 5]) -> [[i64; 32]; 32] {
        let mut maps = [[0i64; 32]; 32];
        let mut blade = 0;
        while blade < 32 {
            let mut acc = [0i64; 32];
            acc[0] = 1;
            let mut i = 0;
            while i < 5 {
                if blade & (1 << i) != 0 {
                    let mut out = [0i64; 32];
                    let mut x = 0;
                    while x < 32 {
                        let mut j = 0;
                        while acc[x] != 0 && j < 5 {
                            let (s, k) = outer_product(x, 1 << j);
                            out[k] += acc[x] * m2[i][j] * s as i64;
                            j += 1;
                        }
                        x += 1;
                    }
                    acc = out;
                }
                i += 1;
            }
            // acc is 2^grade times the blade; scale to D.
            let f = D >> (blade as u32).count_ones();
            let mut k = 0;
            while k < 32 {
                maps[blade][k] = acc[k] * f;
                k += 1;
            }
            blade += 1;
        }
        maps
    }

    const TO_ORTHO: [[i64; 32]; 32] = blade_maps(&CHANGE2);
    const TO_DECLARED: [[i64; 32]; 32] = blade_maps(&INVERSE2);
    const CAP: usize = 4096;

    const fn build() -> ([u64; CAP], usize) {
        let mut table = [0u64; CAP];
        let mut len = 0;
        let mut a = 0;
        while a < 32 {
            let mut b = 0;
            while b < 32 {
                // The product over the orthonormal basis, times D².
                let mut ortho = [0i64; 32];
                let mut x = 0;
                while x < 32 {
                    let mut y = 0;
                    while TO_ORTHO[a][x] != 0 && y < 32 {
                        if TO_ORTHO[b][y] != 0 {
                            let mut s = reorder_sign(x, y) as i64;
                            let mut i = 0;
                            while i < 5 {
                                if x & y & (1 << i) != 0 {
                                    s *= SQUARES[i];
                                }
                                i += 1;
                            }
                            ortho[x ^ y] += TO_ORTHO[a][x] * TO_ORTHO[b][y] * s;
                        }
                        y += 1;
                    }
                    x += 1;
                }
                // Back to the declared basis, times D³.
                let mut declared = [0i64; 32];
                let mut k = 0;
                while k < 32 {
                    let mut z = 0;
                    while ortho[k] != 0 && z < 32 {
                        declared[z] += ortho[k] * TO_DECLARED[k][z];
                        z += 1;
                    }
                    k += 1;
                }
                let mut z = 0;
                while z < 32 {
                    if declared[z] != 0 {
                        let (mut num, mut den) = (declared[z], D * D * D);
                        while num % 2 == 0 && den > 1 {
                            num /= 2;
                            den /= 2;
                        }
                        table[len] = match pack_term(a, b, z, num, den) {
                            Some(t) => t,
                            None => panic!("a null-basis term does not pack"),
                        };
                        len += 1;
                    }
                    z += 1;
                }
                b += 1;
            }
            a += 1;
        }
        (table, len)
    }

    const fn first<const L: usize>(all: &[u64; CAP]) -> [u64; L] {
        let mut out = [0u64; L];
        let mut i = 0;
        while i < L {
            out[i] = all[i];
            i += 1;
        }
        out
    }

    const BUILT: ([u64; CAP], usize) = build();
    const LEN: usize = BUILT.1;
    /// The packed geometric-product table, sorted by `(a, b, k)`.
    pub const TABLE: [u64; LEN] = first::<LEN>(&BUILT.0);

    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    pub struct NullCga;

    impl Algebra for NullCga {
        const DIM: usize = 5;
        const TABLE: Option<&'static [u64]> = Some(&TABLE);
        fn square(i: usize) -> i8 {
            [0, 1, 1, 1, 0][i]
        }
        fn name(i: usize) -> &'static str {
            ["eo", "e1", "e2", "e3", "ei"][i]
        }
    }
}

#[test]
fn null_cga_table_matches_the_engine() {
    let engine: Vec<(usize, usize, usize, i64, i64)> = null_basis()
        .geometric_table()
        .into_iter()
        .map(|(a, b, k, c)| (a, b, k, *c.numer(), *c.denom()))
        .collect();
    let ours: Vec<(usize, usize, usize, i64, i64)> = null_cga::TABLE
        .iter()
        .map(|&t| {
            let t = ga::dense::unpack_term(t);
            (t.a, t.b, t.k, t.num, t.den)
        })
        .collect();
    assert_eq!(ours.len(), engine.len(), "number of terms");
    assert_eq!(ours, engine);
}

fn sig(p: usize, q: usize, r: usize) -> Basis {
    Basis::signature(p, q, r).expect("signature")
}

fn algebras() -> &'static [Alg] {
    static ALGEBRAS: OnceLock<Vec<Alg>> = OnceLock::new();
    ALGEBRAS.get_or_init(|| {
        vec![
            Alg::new(
                "G(3,0,0)",
                sig(3, 0, 0),
                dense_hooks::<Signature<3, 0, 0>, 8>(),
            ),
            Alg::new(
                "G(3,0,1)",
                sig(3, 0, 1),
                dense_hooks::<Signature<3, 0, 1>, 16>(),
            ),
            Alg::new(
                "G(4,1,0)",
                sig(4, 1, 0),
                dense_hooks::<Signature<4, 1, 0>, 32>(),
            ),
            Alg::new(
                "G(4,1,0) null basis eo e1 e2 e3 ei",
                null_basis(),
                dense_hooks::<null_cga::NullCga, 32>(),
            ),
            Alg::new(
                "G(1,3,0)",
                sig(1, 3, 0),
                dense_hooks::<Signature<1, 3, 0>, 16>(),
            ),
            Alg::new(
                "G(0,2,0)",
                sig(0, 2, 0),
                dense_hooks::<Signature<0, 2, 0>, 4>(),
            ),
            Alg::new(
                "G(2,0,0)",
                sig(2, 0, 0),
                dense_hooks::<Signature<2, 0, 0>, 4>(),
            ),
            Alg::new(
                "G(0,0,1)",
                sig(0, 0, 1),
                dense_hooks::<Signature<0, 0, 1>, 2>(),
            ),
            Alg::new(
                "G(2,1,1)",
                sig(2, 1, 1),
                dense_hooks::<Signature<2, 1, 1>, 16>(),
            ),
            Alg::new(
                "PGA e0 e1 e2 e3",
                pga_e0_first(),
                dense_hooks::<PgaE0, 16>(),
            ),
        ]
    })
}

/// Runs `property` on `CASES` values of `strategy(alg)` in every algebra (or those
/// `applies` to), panicking with the algebra and the shrunk input on failure.
fn for_all<S>(
    applies: impl Fn(&Alg) -> bool,
    strategy: impl Fn(&Alg) -> S,
    property: impl Fn(&Alg, S::Value) -> Result<(), TestCaseError>,
) where
    S: Strategy,
    S::Value: Debug,
{
    let mut ran = 0;
    for alg in algebras().iter().filter(|a| applies(a)) {
        let mut runner = TestRunner::new(Config {
            cases: CASES,
            failure_persistence: None,
            ..Config::default()
        });
        if let Err(e) = runner.run(&strategy(alg), |v| property(alg, v)) {
            panic!("{}: {e}", alg.name);
        }
        ran += 1;
    }
    assert!(ran > 0, "the property applies to no algebra");
}

fn every(_: &Alg) -> bool {
    true
}

/// `Ok` if equal exactly.
fn same(what: &str, got: &[f64], want: &[f64]) -> Result<(), TestCaseError> {
    compare(got, want, None).map_err(|e| TestCaseError::fail(format!("{what}: {e}")))
}

fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + y).collect()
}

fn sub(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

fn scale(s: f64, a: &[f64]) -> Vec<f64> {
    a.iter().map(|x| s * x).collect()
}

/// Keeps only the grade-`k` part.
fn grade_part(a: &[f64], k: u32) -> Vec<f64> {
    a.iter()
        .enumerate()
        .map(|(b, &c)| if blade::grade(b) == k { c } else { 0.0 })
        .collect()
}

/// The grades with a non-zero coefficient.
fn grades_present(a: &[f64]) -> Vec<u32> {
    let mut g: Vec<u32> = (0..a.len())
        .filter(|&b| a[b] != 0.0)
        .map(blade::grade)
        .collect();
    g.sort_unstable();
    g.dedup();
    g
}

// ---- strategies ----

fn coeff() -> impl Strategy<Value = f64> + Clone {
    (-3i32..=3).prop_map(f64::from)
}

/// A dense multivector with coefficients in −3…3 on every blade.
fn mv(alg: &Alg) -> BoxedStrategy<Vec<f64>> {
    prop::collection::vec(coeff(), alg.size()).boxed()
}

fn mv2(alg: &Alg) -> BoxedStrategy<(Vec<f64>, Vec<f64>)> {
    (mv(alg), mv(alg)).boxed()
}

fn mv3(alg: &Alg) -> BoxedStrategy<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    (mv(alg), mv(alg), mv(alg)).boxed()
}

/// A homogeneous multivector of a random grade: `(grade, coefficients)`.
fn homogeneous(alg: &Alg) -> BoxedStrategy<(u32, Vec<f64>)> {
    let (n, size) = (alg.n() as u32, alg.size());
    (0..=n, prop::collection::vec(coeff(), size))
        .prop_map(|(k, v)| (k, grade_part(&v, k)))
        .boxed()
}

/// A vector's `n` components.
fn components(alg: &Alg) -> BoxedStrategy<Vec<f64>> {
    prop::collection::vec(coeff(), alg.n()).boxed()
}

/// A product of 1–4 random non-null vectors.
fn versor(alg: &Alg) -> BoxedStrategy<Vec<Vec<f64>>> {
    let metric = alg.metric.clone();
    let non_null = components(alg).prop_filter("non-null vector", move |v| {
        let mut s = 0.0;
        for (i, vi) in v.iter().enumerate() {
            for (j, vj) in v.iter().enumerate() {
                s += vi * vj * metric[i][j];
            }
        }
        s != 0.0
    });
    prop::collection::vec(non_null, 1..=4).boxed()
}

// ---- properties ----

#[test]
fn geometric_product_is_associative() {
    for_all(every, mv3, |alg, (a, b, c)| {
        same(
            "(ab)c vs a(bc)",
            &alg.gp(&alg.gp(&a, &b), &c),
            &alg.gp(&a, &alg.gp(&b, &c)),
        )
    });
}

#[test]
fn every_product_is_bilinear() {
    for_all(
        every,
        |alg| (mv3(alg), coeff()),
        |alg, ((a, b, c), s)| {
            for op in Product::ALL {
                let name = op.name();
                same(
                    &format!("{name}: a(b + c)"),
                    &alg.p(op, &a, &add(&b, &c)),
                    &add(&alg.p(op, &a, &b), &alg.p(op, &a, &c)),
                )?;
                same(
                    &format!("{name}: (a + b)c"),
                    &alg.p(op, &add(&a, &b), &c),
                    &add(&alg.p(op, &a, &c), &alg.p(op, &b, &c)),
                )?;
                same(
                    &format!("{name}: (sa)b"),
                    &alg.p(op, &scale(s, &a), &b),
                    &scale(s, &alg.p(op, &a, &b)),
                )?;
            }
            Ok(())
        },
    );
}

#[test]
fn scalars_act_as_scalars() {
    for_all(
        every,
        |alg| (mv(alg), coeff()),
        |alg, (a, s)| {
            let one = alg.scalar(1.0);
            same("1 a", &alg.gp(&one, &a), &a)?;
            same("a 1", &alg.gp(&a, &one), &a)?;
            same("s a", &alg.gp(&alg.scalar(s), &a), &scale(s, &a))?;
            same("a s", &alg.gp(&a, &alg.scalar(s)), &scale(s, &a))?;
            same(
                "s ∧ a",
                &alg.p(Product::Outer, &alg.scalar(s), &a),
                &scale(s, &a),
            )?;
            same(
                "s ⌋ a",
                &alg.p(Product::LeftContraction, &alg.scalar(s), &a),
                &scale(s, &a),
            )?;
            same(
                "a ⌊ s",
                &alg.p(Product::RightContraction, &a, &alg.scalar(s)),
                &scale(s, &a),
            )
        },
    );
}

#[test]
fn vectors_square_to_the_metric() {
    for_all(
        every,
        |alg| (components(alg), components(alg)),
        |alg, (u, v)| {
            let (x, y) = (alg.vector(&u), alg.vector(&v));
            same("v v", &alg.gp(&y, &y), &alg.scalar(alg.dot(&v, &v)))?;
            // uv + vu = 2 u·v
            same(
                "u v + v u",
                &add(&alg.gp(&x, &y), &alg.gp(&y, &x)),
                &alg.scalar(2.0 * alg.dot(&u, &v)),
            )?;
            same(
                "u | v",
                &alg.p(Product::FatDot, &x, &y),
                &alg.scalar(alg.dot(&u, &v)),
            )?;
            same(
                "u ⌋ v",
                &alg.p(Product::LeftContraction, &x, &y),
                &alg.scalar(alg.dot(&u, &v)),
            )
        },
    );
}

#[test]
fn metric_is_symmetric_and_matches_basis_vectors() {
    for alg in algebras() {
        let n = alg.n();
        for i in 0..n {
            for j in 0..n {
                assert_eq!(alg.metric[i][j], alg.metric[j][i], "{}: metric", alg.name);
                let (ei, ej) = (
                    alg.alg.basis_blade::<f64>(1 << i),
                    alg.alg.basis_blade(1 << j),
                );
                let sym = add(&alg.gp(&ei, &ej), &alg.gp(&ej, &ei));
                assert_eq!(
                    sym,
                    alg.scalar(2.0 * alg.metric[i][j]),
                    "{}: e{i} e{j}",
                    alg.name
                );
            }
        }
    }
}

#[test]
fn outer_product_of_vectors_is_antisymmetric() {
    for_all(
        every,
        |alg| (components(alg), components(alg)),
        |alg, (u, v)| {
            let (x, y) = (alg.vector(&u), alg.vector(&v));
            let xy = alg.p(Product::Outer, &x, &y);
            same(
                "u ∧ v vs −v ∧ u",
                &xy,
                &scale(-1.0, &alg.p(Product::Outer, &y, &x)),
            )?;
            same(
                "v ∧ v",
                &alg.p(Product::Outer, &y, &y),
                &vec![0.0; alg.size()],
            )?;
            // For vectors, u ∧ v = (uv − vu)/2 = u × v in any basis.
            same("u ∧ v vs u × v", &xy, &alg.p(Product::Commutator, &x, &y))
        },
    );
}

#[test]
fn outer_product_is_associative() {
    for_all(every, mv3, |alg, (a, b, c)| {
        let o = |x: &[f64], y: &[f64]| alg.p(Product::Outer, x, y);
        same(
            "(a ∧ b) ∧ c vs a ∧ (b ∧ c)",
            &o(&o(&a, &b), &c),
            &o(&a, &o(&b, &c)),
        )
    });
}

#[test]
fn reverse_involute_and_conjugate_of_products() {
    for_all(every, mv2, |alg, (a, b)| {
        let ab = alg.gp(&a, &b);
        let (r, i, c) = (Unary::Reverse, Unary::Involute, Unary::Conjugate);
        same(
            "(ab)~ vs b̃ã",
            &alg.u(r, &ab),
            &alg.gp(&alg.u(r, &b), &alg.u(r, &a)),
        )?;
        same(
            "(ab)^ vs â b̂",
            &alg.u(i, &ab),
            &alg.gp(&alg.u(i, &a), &alg.u(i, &b)),
        )?;
        same(
            "(ab)‾ vs b̄ ā",
            &alg.u(c, &ab),
            &alg.gp(&alg.u(c, &b), &alg.u(c, &a)),
        )?;
        same("ã~", &alg.u(r, &alg.u(r, &a)), &a)?;
        same(
            "conjugate = reverse ∘ involute",
            &alg.u(c, &a),
            &alg.u(r, &alg.u(i, &a)),
        )
    });
}

#[test]
fn grade_rules_of_every_product() {
    for_all(
        every,
        |alg| (homogeneous(alg), homogeneous(alg)),
        |alg, ((r, a), (s, b))| {
            let n = alg.n() as u32;
            let ab = alg.gp(&a, &b);
            // Geometric: grades |r−s|, |r−s|+2, …, at most min(r+s, 2n−r−s).
            let (lo, hi) = (r.abs_diff(s), (r + s).min(2 * n - r - s));
            for g in grades_present(&ab) {
                prop_assert!(
                    g >= lo && g <= hi && (g - lo) % 2 == 0,
                    "geometric of grades {r}, {s} has grade {g}"
                );
            }
            let zero = vec![0.0; alg.size()];
            // Each grade-selecting product is that grade of the geometric product.
            let selected = |k: Option<u32>| match k {
                Some(k) => grade_part(&ab, k),
                None => zero.clone(),
            };
            same(
                "a ∧ b",
                &alg.p(Product::Outer, &a, &b),
                &selected(Some(r + s)),
            )?;
            same(
                "a ⌋ b",
                &alg.p(Product::LeftContraction, &a, &b),
                &selected(s.checked_sub(r)),
            )?;
            same(
                "a ⌊ b",
                &alg.p(Product::RightContraction, &a, &b),
                &selected(r.checked_sub(s)),
            )?;
            same("⟨ab⟩₀", &alg.p(Product::Scalar, &a, &b), &selected(Some(0)))?;
            same(
                "a | b",
                &alg.p(Product::FatDot, &a, &b),
                &selected(Some(lo)),
            )?;
            // Grade of the outer product and the contractions, directly.
            for (op, want) in [
                (Product::Outer, (r + s <= n).then_some(r + s)),
                (Product::LeftContraction, s.checked_sub(r)),
                (Product::RightContraction, r.checked_sub(s)),
                (Product::Scalar, (r == s).then_some(0)),
                (Product::FatDot, Some(lo)),
                (Product::Regressive, (r + s).checked_sub(n)),
            ] {
                let got = grades_present(&alg.p(op, &a, &b));
                prop_assert!(
                    got.iter().all(|g| Some(*g) == want),
                    "{} of grades {r}, {s} has grades {got:?}, allowed {want:?}",
                    op.name()
                );
            }
            // Commutator: (ab − ba)/2, within the geometric product's grades.
            let comm = alg.p(Product::Commutator, &a, &b);
            same("a × b", &comm, &scale(0.5, &sub(&ab, &alg.gp(&b, &a))))?;
            for g in grades_present(&comm) {
                prop_assert!(g >= lo && g <= hi, "commutator of {r}, {s} has grade {g}");
            }
            Ok(())
        },
    );
}

#[test]
fn commutator_satisfies_jacobi() {
    for_all(every, mv3, |alg, (a, b, c)| {
        let x = |p: &[f64], q: &[f64]| alg.p(Product::Commutator, p, q);
        let sum = add(
            &add(&x(&a, &x(&b, &c)), &x(&b, &x(&c, &a))),
            &x(&c, &x(&a, &b)),
        );
        same("a×(b×c) + b×(c×a) + c×(a×b)", &sum, &vec![0.0; alg.size()])?;
        same("a × b = −b × a", &x(&a, &b), &scale(-1.0, &x(&b, &a)))
    });
}

/// `J` by hand from [`blade::right_complement`].
fn hand_complement(n: usize, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    for (k, &c) in x.iter().enumerate() {
        let (s, j) = blade::right_complement(k, n);
        y[j] = f64::from(s) * c;
    }
    y
}

/// `J⁻¹` by hand: `J(e_A) = s e_B` gives `J⁻¹(e_B) = s e_A`.
fn hand_inverse_complement(n: usize, y: &[f64]) -> Vec<f64> {
    (0..y.len())
        .map(|a| {
            let (s, b) = blade::right_complement(a, n);
            f64::from(s) * y[b]
        })
        .collect()
}

/// The outer product by hand from [`blade::outer_product`].
fn hand_outer(x: &[f64], y: &[f64]) -> Vec<f64> {
    let mut z = vec![0.0; x.len()];
    for (a, &ca) in x.iter().enumerate() {
        for (b, &cb) in y.iter().enumerate() {
            let (s, k) = blade::outer_product(a, b);
            z[k] += f64::from(s) * ca * cb;
        }
    }
    z
}

#[test]
fn regressive_product_is_dual_to_the_outer_product() {
    for_all(every, mv2, |alg, (a, b)| {
        let n = alg.n();
        let j = |x: &[f64]| alg.u(Unary::RightComplement, x);
        let vee = alg.p(Product::Regressive, &a, &b);
        same("J(a) by hand", &j(&a), &hand_complement(n, &a))?;
        same("J⁻¹(J(a))", &hand_inverse_complement(n, &j(&a)), &a)?;
        same(
            "J(a ∨ b) vs J(a) ∧ J(b)",
            &j(&vee),
            &alg.p(Product::Outer, &j(&a), &j(&b)),
        )?;
        same(
            "a ∨ b vs J⁻¹(J(a) ∧ J(b)) by hand",
            &vee,
            &hand_inverse_complement(
                n,
                &hand_outer(&hand_complement(n, &a), &hand_complement(n, &b)),
            ),
        )?;
        // a ∨ I = a, with I = J(1) the declared pseudoscalar.
        same(
            "a ∨ I",
            &alg.p(Product::Regressive, &a, &j(&alg.scalar(1.0))),
            &a,
        )
    });
}

/// `max |x_k − y_k| ≤ tol`.
fn close(what: &str, got: &[f64], want: &[f64], tol: f64) -> Result<(), TestCaseError> {
    let err = got
        .iter()
        .zip(want)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    if err <= tol {
        Ok(())
    } else {
        Err(TestCaseError::fail(format!(
            "{what}: error {err:e} > {tol:e}: got {got:?}, want {want:?}"
        )))
    }
}

fn l1(x: &[f64]) -> f64 {
    x.iter().map(|c| c.abs()).sum()
}

#[test]
fn versors_times_their_inverse_are_one() {
    for_all(Alg::has_non_null_vectors, versor, |alg, vectors| {
        let a = vectors
            .iter()
            .fold(alg.scalar(1.0), |acc, v| alg.gp(&acc, &alg.vector(v)));
        // a ã is exactly the product of the squares of the vectors.
        let squares: f64 = vectors.iter().map(|v| alg.dot(v, v)).product();
        let a_rev = alg.u(Unary::Reverse, &a);
        same("a ã", &alg.gp(&a, &a_rev), &alg.scalar(squares))?;
        let inv = alg
            .alg
            .versor_inverse(&a, 1e-12)
            .ok_or_else(|| TestCaseError::fail("versor_inverse returned None for a versor"))?;
        let tol = 1e-12 * l1(&a) * l1(&inv);
        close("a a⁻¹", &alg.gp(&a, &inv), &alg.scalar(1.0), tol)?;
        close("a⁻¹ a", &alg.gp(&inv, &a), &alg.scalar(1.0), tol)?;
        if let Some(d) = alg.dense {
            (d.inverse)(&alg.alg, &a).map_err(TestCaseError::fail)?;
        }
        Ok(())
    });
}

#[test]
fn dyn_algebra_equals_compile_time_multivector() {
    for_all(
        |alg| alg.dense.is_some(),
        mv2,
        |alg, (a, b)| {
            let d = alg.dense.expect("filtered");
            (d.agrees)(&alg.alg, &a, &b).map_err(TestCaseError::fail)
        },
    );
}

fn dense_agrees<A: Algebra, const N: usize>(
    alg: &DynAlgebra,
    a: &[f64],
    b: &[f64],
) -> Result<(), String> {
    let ma = Multivector::<f64, A, N>::from_coeffs(a.try_into().map_err(|_| "size of a")?);
    let mb = Multivector::<f64, A, N>::from_coeffs(b.try_into().map_err(|_| "size of b")?);
    let check = |what: &str, got: &Multivector<f64, A, N>, want: &[f64]| {
        compare(&got.coeffs, want, None).map_err(|e| format!("{what}: {e}"))
    };
    for op in Product::ALL {
        let want = alg.product(op, a, b);
        check(op.name(), &ma.product(op, &mb), &want)?;
        match op {
            Product::Geometric => check("a * b", &(ma * mb), &want)?,
            Product::Outer => check("a ^ b", &(ma ^ mb), &want)?,
            Product::FatDot => check("a | b", &(ma | mb), &want)?,
            Product::Regressive => check("a & b", &(ma & mb), &want)?,
            _ => {}
        }
    }
    for op in Unary::ALL {
        check(op.name(), &ma.unary(op), &alg.unary(op, a))?;
    }
    check("!a", &!ma, &alg.unary(Unary::RightComplement, a))?;
    check("sandwich", &ma.sandwich(&mb), &alg.sandwich(a, b))?;
    check("a + b", &(ma + mb), &add(a, b))?;
    check("a - b", &(ma - mb), &sub(a, b))?;
    check("-a", &(-ma), &scale(-1.0, a))
}

fn dense_inverse<A: Algebra, const N: usize>(alg: &DynAlgebra, a: &[f64]) -> Result<(), String> {
    let ma = Multivector::<f64, A, N>::from_coeffs(a.try_into().map_err(|_| "size of a")?);
    let want = alg
        .versor_inverse(a, 1e-12)
        .ok_or("DynAlgebra::versor_inverse returned None")?;
    let got = ma
        .versor_inverse()
        .ok_or("Multivector::versor_inverse returned None for a versor")?;
    // ã / s against ã · (1/s): equal to rounding.
    let tol = 4.0 * f64::EPSILON * want.iter().fold(0.0, |m: f64, c| m.max(c.abs()));
    let err = got
        .coeffs
        .iter()
        .zip(&want)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    if err <= tol {
        Ok(())
    } else {
        Err(format!(
            "versor_inverse: Multivector {:?} vs DynAlgebra {want:?}",
            got.coeffs
        ))
    }
}

// ---- regression tests for two ga-core bugs found by this suite (now fixed) ----

/// The commutator once computed `(ab − ba) · from_ratio(1, 2)`, which truncates to 0
/// for an integer scalar; it must stay exact, although in an orthogonal basis `(e_A e_B − e_B e_A)/2` is integral
/// (0 or `e_A e_B`).
#[test]
fn commutator_of_integer_multivectors() {
    type G3i = Multivector<i64, Signature<3, 0, 0>, 8>;
    let (e1, e2, e12) = (
        G3i::basis_blade(0b001),
        G3i::basis_blade(0b010),
        G3i::basis_blade(0b011),
    );
    let g3 = DynAlgebra::signature(3, 0, 0).expect("G(3,0,0)");
    let dynamic = g3.product(
        Product::Commutator,
        &g3.basis_blade::<i64>(0b001),
        &g3.basis_blade::<i64>(0b010),
    );
    assert_eq!(
        e1.product(Product::Commutator, &e2).coeffs,
        e12.coeffs,
        "Multivector: e1 × e2 = e12"
    );
    assert_eq!(
        dynamic,
        g3.basis_blade::<i64>(0b011),
        "DynAlgebra: e1 × e2 = e12"
    );
}

/// `Multivector::versor_inverse` once required every non-scalar coefficient of `a ã`
/// to be exactly 0, so rounding made it return `None` for ordinary f64 versors, here the
/// rotor `(0.1 e1 + 0.2 e2 + 0.3 e3)(0.4 e1 + 0.5 e2 + 0.6 e3)`, whose `a ã` has an
/// `e13` coefficient of −1.2e-18. (`DynAlgebra::versor_inverse` takes a tolerance.)
#[test]
fn versor_inverse_of_an_f64_rotor() {
    type G3 = Multivector<f64, Signature<3, 0, 0>, 8>;
    let v = |x: f64, y: f64, z: f64| {
        let mut m = G3::zero();
        (m[0b001], m[0b010], m[0b100]) = (x, y, z);
        m
    };
    let r = v(0.1, 0.2, 0.3) * v(0.4, 0.5, 0.6);
    let inv = r
        .versor_inverse()
        .expect("a product of two non-null vectors is invertible");
    let one = r * inv;
    assert!((one[0] - 1.0).abs() < 1e-12 && one.coeffs[1..].iter().all(|c| c.abs() < 1e-12));
}
