//! The product benchmarks in two more regimes than one call on `black_box`ed values:
//! a batch (`out[k] = a[k] ∘ b[k]` over arrays in memory, the throughput of a loop
//! over many values) and a chain (`x = x ∘ b[k]`, each product waiting for the last:
//! the latency of composing a kinematic chain). A single call through `black_box`
//! measures how the values are spilled and reloaded around it as much as the product
//! itself, and that code differs with the value's type; the two regimes here do not
//! have that overhead.

use criterion::black_box;

/// The number of pairs in a batch and of links in a chain.
pub const LEN: usize = 256;

/// `out[k] = f(a[k], b[k])` for every `k`.
#[inline(always)]
pub fn batch<X: Copy>(a: &[X], b: &[X], out: &mut [X], f: impl Fn(X, X) -> X) {
    let (a, b) = (black_box(a), black_box(b));
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = f(*x, *y);
    }
    black_box(out);
}

/// `x = f(x, b[k])` over `b`, from `x0`.
#[inline(always)]
pub fn chain<X: Copy>(x0: X, b: &[X], f: impl Fn(X, X) -> X) -> X {
    let mut x = black_box(x0);
    for y in black_box(b) {
        x = f(x, *y);
    }
    black_box(x)
}

/// Panics unless `f` computes the expected values on every batch pair and every prefix
/// of the chain: `value(f(a[k], b[k])) ≈ expect(k, false)` and
/// `value(a[0] ∘ b[0] ∘ … ∘ b[k]) ≈ expect(k, true)`, both up to a global sign (a
/// motor and its negative are the same motion), to `tol` times the largest magnitude.
pub fn check<X: Copy>(
    (a, b, f): (&[X], &[X], impl Fn(X, X) -> X),
    value: impl Fn(&X) -> Vec<f64>,
    expect: impl Fn(usize, bool) -> Vec<f64>,
    tol: f64,
    what: &str,
) {
    assert!(a.len() == LEN && b.len() == LEN, "{what}: {LEN} pairs");
    let close = |v: Vec<f64>, e: Vec<f64>, how: &str, k: usize| {
        let scale = e.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let err = |s: f64| {
            v.iter()
                .zip(&e)
                .map(|(x, y)| (x - s * y).abs())
                .fold(0.0, f64::max)
        };
        let err = err(1.0).min(err(-1.0));
        assert!(
            err <= tol * scale,
            "{what} {how} {k}: off by {err:e}\n  {v:?}\n  {e:?}"
        );
    };
    let mut x = a[0];
    for k in 0..LEN {
        close(value(&f(a[k], b[k])), expect(k, false), "batch pair", k);
        x = f(x, b[k]);
        close(value(&x), expect(k, true), "chain after product", k);
    }
}
