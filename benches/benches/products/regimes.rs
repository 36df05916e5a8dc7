//! The product benchmarks in two more regimes than one call on `black_box`ed values:
//! a batch (`out[k] = a[k] ∘ b[k]` over arrays in memory, the throughput of a loop
//! over many values) and a chain (`x = x ∘ b[k]`, each product waiting for the last:
//! the latency of composing a kinematic chain). A single call through `black_box`
//! measures how the values are spilled and reloaded around it as much as the product
//! itself, and that code differs with the value's type; the two regimes here do not
//! have that overhead. Also the paired timing of two variants ([`paired`]).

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

/// Alternates short blocks of `a` and `b` (`iters` calls each, the order swapped every
/// round) and returns the per-call medians and the median and quartiles of the per-round
/// ratios `t_a / t_b`: a ratio that load drifting on a shared machine mostly cancels, unlike
/// two criterion runs taken seconds apart.
pub fn paired(iters: u32, rounds: usize, mut a: impl FnMut(), mut b: impl FnMut()) -> [f64; 5] {
    use std::time::Instant;
    let time = |f: &mut dyn FnMut()| {
        let t0 = Instant::now();
        for _ in 0..iters {
            f();
        }
        t0.elapsed().as_secs_f64() * 1e9 / iters as f64
    };
    for _ in 0..rounds / 10 {
        time(&mut a);
        time(&mut b);
    }
    let (mut ta, mut tb, mut r) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..rounds {
        let (x, y) = if k % 2 == 0 {
            let x = time(&mut a);
            (x, time(&mut b))
        } else {
            let y = time(&mut b);
            (time(&mut a), y)
        };
        ta.push(x);
        tb.push(y);
        r.push(x / y);
    }
    let q = |v: &mut Vec<f64>, f: f64| {
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * f).round() as usize]
    };
    [
        q(&mut ta, 0.5),
        q(&mut tb, 0.5),
        q(&mut r, 0.5),
        q(&mut r, 0.25),
        q(&mut r, 0.75),
    ]
}
