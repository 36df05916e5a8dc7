//! `#[simd]` types: blades stored in lanes, and their geometric products as lane-wise
//! multiplies and adds.
//!
//! # Layout
//!
//! A `#[simd]` type keeps its named public fields, but the struct is
//! `#[repr(C, align(16))]` and its fields are stored in the order [`lane_order`]
//! chooses: groups of four consecutive fields (an `f32×4` register, an `f64×4` with
//! AVX2, two `f64×2`), the last group padded. The order makes the blades of each group
//! a coset `c ⊕ H` of a four-element subgroup `H` of the blade masks under `⊕`: the
//! geometric product of two blades has the mask `x ⊕ y` (plus, in a non-orthogonal
//! basis, the terms its metric adds), so the field `aᵢ` times a group of the other
//! operand lands in one group of the result, permuted. For a motor this is the
//! quaternion split `(1, e23, e31, e12)`, `(e01, e0123, e03, e02)`.
//!
//! # Kernels
//!
//! Each output group is `Σ broadcast(aᵢ) · gather(b)`, one term per field `aᵢ` of the
//! left operand (more when a lane holds several terms with the same `aᵢ`), in the
//! order the scalar code sums: `aᵢ` in declared order. A gather is a permutation of one
//! group of `b` (one shuffle), of two groups where the instruction set has it, or a
//! lane-by-lane build; the signs and coefficients of its lanes are an `xor` with a
//! sign mask or a multiply by constants, shared by every term using the same gather.
//! So without FMA each lane computes exactly what the scalar code computes, in the same
//! order; with `target_feature = "fma"` the multiply-adds are fused.
//!
//! `a >> b` keeps the scalar closed form: the same scheme run twice, `p = a b` into
//! lanes and then `b`'s blades of `p ã`, measured 0.39–0.82 times its speed for the PGA
//! motor on a point (`benches/results/macro_simd.md`), the closed form's shared
//! quadratic terms being what a lane layout of two products cannot share.
//!
//! # Dispatch
//!
//! The types stay generic over the scalar `T`. A product between `#[simd]` types asks
//! `core::any::Any` whether `T` is `f32` or `f64` (both sides are `'static`, so this is
//! decided at compile time and costs nothing after inlining) and calls the kernel; any
//! other `T` (`i64`, rationals) runs the scalar code, so exact scalars stay exact.
//! Kernels exist for `x86_64` (SSE2, FMA and AVX2 when `target_feature` enables them)
//! and `aarch64` (NEON); elsewhere the scalar code runs.

use super::{negated, Expander, Polys};
use crate::model::TypeModel;
use ga_core::basis::Rational;
use ga_core::Product;
use num_traits::{One, Signed, Zero};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write;

mod isa;

use isa::{constants, helpers, literal, Isa, ISAS};

/// The order in which the fields of a `#[simd]` type with these (canonical) masks are
/// stored: indices into `masks`. Among the layouts whose groups of four are cosets of a
/// subgroup of the masks under `⊕` (and the declared order), the one whose own
/// geometric product (`product`: the blades of two blades' product) needs the fewest
/// lane-wise multiplies; ties to the first found from the scalar (or the first blade).
/// At most [`LAYOUT_CANDIDATES`] distinct subgroups are compared (each costs `|masks|²`
/// products to evaluate; a motor's blades have 7).
pub fn lane_order(masks: &[usize], product: &dyn Fn(usize, usize) -> Vec<usize>) -> Vec<usize> {
    let n = masks.len();
    let declared: Vec<usize> = (0..n).collect();
    if n % 4 != 0 {
        return declared;
    }
    let set: BTreeSet<usize> = masks.iter().copied().collect();
    let s0 = if set.contains(&0) { 0 } else { masks[0] };
    let diffs: Vec<usize> = masks.iter().map(|m| m ^ s0).filter(|&d| d != 0).collect();
    let closed = |g: usize| masks.iter().all(|m| set.contains(&(m ^ g)));
    let index = |m: usize| masks.iter().position(|&x| x == m);
    let mut candidates = Vec::new();
    let mut seen = BTreeSet::new();
    for (i, &g1) in diffs.iter().enumerate() {
        if !closed(g1) {
            continue;
        }
        for &g2 in &diffs[i + 1..] {
            let mut h = [g1, g2, g1 ^ g2];
            h.sort_unstable();
            if !closed(g2) || !seen.insert(h) {
                continue;
            }
            let mut order = Vec::with_capacity(n);
            let mut placed = vec![false; n];
            for c in std::iter::once(s0).chain(masks.iter().copied()) {
                let Some(ci) = index(c) else { continue };
                if placed[ci] {
                    continue;
                }
                for h in [0, g1, g2, g1 ^ g2] {
                    if let Some(j) = index(c ^ h) {
                        if !placed[j] {
                            placed[j] = true;
                            order.push(j);
                        }
                    }
                }
            }
            if order.len() == n {
                candidates.push(order);
            }
            if candidates.len() == LAYOUT_CANDIDATES {
                break;
            }
        }
        if candidates.len() == LAYOUT_CANDIDATES {
            break;
        }
    }
    candidates.push(declared);
    // Multiplies of the self product in a layout: per left field and output group, the
    // most terms any lane of the group has with that field.
    let cost = |order: &[usize]| -> usize {
        let mut slot = BTreeMap::new();
        for (s, &f) in order.iter().enumerate() {
            slot.insert(masks[f], s);
        }
        let mut counts: BTreeMap<(usize, usize, usize), usize> = BTreeMap::new();
        for (x, &mx) in masks.iter().enumerate() {
            for &my in masks {
                for k in product(mx, my) {
                    if let Some(&s) = slot.get(&k) {
                        *counts.entry((x, s / 4, s % 4)).or_default() += 1;
                    }
                }
            }
        }
        let mut columns: BTreeMap<(usize, usize), usize> = BTreeMap::new();
        for ((x, g, _), c) in counts {
            let e = columns.entry((x, g)).or_default();
            *e = (*e).max(c);
        }
        columns.values().sum()
    };
    let mut best = 0;
    let mut best_cost = usize::MAX;
    for (i, c) in candidates.iter().enumerate() {
        let k = cost(c);
        if k < best_cost {
            best = i;
            best_cost = k;
        }
    }
    candidates.swap_remove(best)
}

/// How many coset layouts [`lane_order`] compares at most.
pub const LAYOUT_CANDIDATES: usize = 16;

/// An operand of a kernel: the names of its registers, group by group.
struct Operand {
    regs: Vec<String>,
}

/// The lanes of a bilinear map: for each output slot, the terms `c · x[i] · y[j]` with
/// `i` an index into the left operand's variables and `j` a slot of the right operand,
/// in the scalar code's summation order.
type LaneTerms = Vec<Vec<(usize, usize, Rational)>>;

/// The slots of `order` (field indices in memory order) padded to whole groups.
fn slots(order: &[usize], w: usize) -> Vec<Option<usize>> {
    let mut s: Vec<Option<usize>> = order.iter().map(|&i| Some(i)).collect();
    while s.len() % w != 0 {
        s.push(None);
    }
    s
}

/// Emits `out{g}` registers for a bilinear map: `x_slot[i]` is the slot of the left
/// operand's variable `i`.
fn emit_bilinear(
    isa: Isa,
    code: &mut String,
    prefix: &str,
    terms: &LaneTerms,
    x: &Operand,
    x_slot: &[usize],
    y: &Operand,
) -> Vec<String> {
    let w = isa.width();
    let groups = terms.len() / w;
    let mut splats: HashMap<usize, String> = HashMap::new();
    let mut gathers: HashMap<Vec<Option<(usize, Rational)>>, String> = HashMap::new();
    let mut outs = Vec::new();
    for g in 0..groups {
        // Left variable -> per lane, its terms (slot of y, coefficient) in order.
        let mut by_x: BTreeMap<usize, Vec<Vec<(usize, Rational)>>> = BTreeMap::new();
        for l in 0..w {
            for &(i, j, c) in &terms[g * w + l] {
                by_x.entry(i).or_insert_with(|| vec![Vec::new(); w])[l].push((j, c));
            }
        }
        let out = format!("{prefix}{g}");
        let mut first = true;
        for (i, per_lane) in &by_x {
            let depth = per_lane.iter().map(Vec::len).max().unwrap_or(0);
            for k in 0..depth {
                let key: Vec<Option<(usize, Rational)>> =
                    per_lane.iter().map(|t| t.get(k).copied()).collect();
                let gname = match gathers.get(&key) {
                    Some(n) => n.clone(),
                    None => {
                        let n = format!("{prefix}g{}", gathers.len());
                        let expr = gather(isa, &y.regs, &key);
                        let _ = writeln!(code, "let {n} = {expr};");
                        gathers.insert(key, n.clone());
                        n
                    }
                };
                let sname = match splats.get(i) {
                    Some(n) => n.clone(),
                    None => {
                        let slot = x_slot[*i];
                        let n = format!("{prefix}s{i}");
                        let expr = isa.splat(&x.regs[slot / w], slot % w);
                        let _ = writeln!(code, "let {n} = {expr};");
                        splats.insert(*i, n.clone());
                        n
                    }
                };
                if first {
                    let _ = writeln!(code, "let mut {out} = {};", isa.mul(&sname, &gname));
                    first = false;
                } else {
                    let _ = writeln!(
                        code,
                        "{out} = madd_{}({sname}, {gname}, {out});",
                        isa.suffix()
                    );
                }
            }
        }
        if first {
            let zeros = vec![format!("0.0{}", isa.elem()); w];
            let _ = writeln!(code, "let {out} = {};", isa.set(&zeros));
        }
        outs.push(out);
    }
    outs
}

/// The register whose lane `l` is `c_l · y[slot_l]` (zero for an empty lane).
fn gather(isa: Isa, regs: &[String], lanes: &[Option<(usize, Rational)>]) -> String {
    let w = isa.width();
    let present: Vec<(usize, usize)> = lanes
        .iter()
        .flatten()
        .map(|&(s, _)| (s / w, s % w))
        .collect();
    let groups: BTreeSet<usize> = present.iter().map(|p| p.0).collect();
    // The register and lane each output lane reads; empty lanes read their own lane
    // of the first register used (and are zeroed by the coefficients).
    let g0 = present.first().map_or(0, |p| p.0);
    let src: Vec<(usize, usize)> = lanes
        .iter()
        .enumerate()
        .map(|(l, t)| t.map_or((g0, l), |(s, _)| (s / w, s % w)))
        .collect();
    let coeffs: Vec<Rational> = lanes
        .iter()
        .map(|t| t.map_or_else(Rational::zero, |(_, c)| c))
        .collect();
    let raw = if groups.len() <= 1 {
        let p: Vec<usize> = src.iter().map(|s| s.1).collect();
        Some(isa.perm1(&regs[g0], &p))
    } else {
        // Fill empty lanes so that the two-register pattern can hold.
        let mut filled = src.clone();
        if isa == Isa::SseF32 {
            let lo = lanes[..2].iter().flatten().next().map(|&(s, _)| s / w);
            let hi = lanes[2..].iter().flatten().next().map(|&(s, _)| s / w);
            for (l, f) in filled.iter_mut().enumerate() {
                if lanes[l].is_none() {
                    let g = if l < 2 { lo.or(hi) } else { hi.or(lo) };
                    *f = (g.unwrap_or(g0), l);
                }
            }
        }
        if groups.len() == 2 {
            isa.perm2(regs, &filled)
        } else {
            None
        }
    };
    let all_present = lanes.iter().all(Option::is_some);
    match raw {
        Some(r) if coeffs.iter().all(|c| c.is_one()) && all_present => r,
        Some(r) if coeffs.iter().all(|c| c.abs().is_one()) => {
            let neg: Vec<bool> = coeffs.iter().map(|c| c.is_negative()).collect();
            isa.flip(&r, &neg)
        }
        Some(r) => isa.mul(&r, &constants(isa, &coeffs)),
        None => {
            // Lane by lane: the coefficient folded into each lane.
            let vals: Vec<String> = lanes
                .iter()
                .map(|t| match t {
                    None => format!("0.0{}", isa.elem()),
                    Some((s, c)) => {
                        let v = isa.lane(&regs[s / w], s % w);
                        if c.is_one() {
                            v
                        } else if (-*c).is_one() {
                            format!("-{v}")
                        } else {
                            format!("{v} * {}", literal(isa, c))
                        }
                    }
                })
                .collect();
            isa.set(&vals)
        }
    }
}

/// One kernel's code: loads, the bilinear steps, the store.
struct KernelBuilder {
    isa: Isa,
    code: String,
}

impl KernelBuilder {
    /// Registers holding `name`'s fields in the slots of `order` (full groups loaded,
    /// the last partial group built from its fields).
    fn load(&mut self, name: &str, t: &TypeModel, order: &[usize]) -> Operand {
        let (isa, w, e) = (self.isa, self.isa.width(), self.isa.elem());
        let sl = slots(order, w);
        let _ = writeln!(self.code, "let p{name} = {name} as *const _ as *const {e};");
        let mut regs = Vec::new();
        for (g, chunk) in sl.chunks(w).enumerate() {
            let r = format!("{name}{g}");
            let expr = if chunk.iter().all(Option::is_some) {
                format!("unsafe {{ load_{}(p{name}.add({})) }}", isa.suffix(), g * w)
            } else {
                let lanes: Vec<String> = chunk
                    .iter()
                    .map(|s| match s {
                        Some(i) => format!("{name}.{}", t.blades[*i].field),
                        None => format!("0.0{e}"),
                    })
                    .collect();
                isa.set(&lanes)
            };
            let _ = writeln!(self.code, "let {r} = {expr};");
            regs.push(r);
        }
        Operand { regs }
    }
}

impl Expander<'_> {
    /// Whether the kernels of this instruction set can be used for these types (AVX
    /// stores whole `f64×4` groups: every type a multiple of four fields).
    fn isa_fits(&self, isa: Isa, types: &[usize]) -> bool {
        isa != Isa::AvxF64 || types.iter().all(|&t| self.ty(t).blades.len() % 4 == 0)
    }

    /// The lane terms of `polys` (canonical masks; variables `0..na` of `a`, the rest
    /// of `b`) for an output type `o` stored in `o_order`, `b` in `b_order`.
    fn lane_terms(
        &self,
        polys: &Polys,
        na: usize,
        o: &TypeModel,
        o_order: &[usize],
        b_order: &[usize],
        w: usize,
    ) -> LaneTerms {
        let b_slot = inverse(b_order);
        slots(o_order, w)
            .iter()
            .map(|s| {
                let Some(f) = s else { return Vec::new() };
                let bm = &o.blades[*f];
                let p = polys.get(&bm.mask).cloned().unwrap_or_default();
                let p = if bm.sign < 0 { negated(&p) } else { p };
                p.terms
                    .iter()
                    .map(|(m, c)| (m[0] as usize, b_slot[m[1] as usize - na], *c))
                    .collect()
            })
            .collect()
    }

    /// The kernels of `a ∘ b` for every instruction set, and the dispatch to put in
    /// front of the scalar body; `None` unless `a`, `b` and the result are `#[simd]`.
    pub(super) fn simd_product(
        &mut self,
        op: Product,
        ai: usize,
        bi: usize,
        oi: usize,
        polys: &Polys,
    ) -> Option<String> {
        let (a, b, o) = (self.ty(ai), self.ty(bi), self.ty(oi));
        if op != Product::Geometric || !(a.simd && b.simd && o.simd) {
            return None;
        }
        let name = format!("geometric_{}_{}", a.name, b.name);
        let na = a.blades.len();
        let mut kernels = Vec::new();
        for isa in ISAS {
            if !self.isa_fits(isa, &[ai, bi, oi]) {
                continue;
            }
            let w = isa.width();
            let terms = self.lane_terms(polys, na, o, &o.lanes, &b.lanes, w);
            let mut k = KernelBuilder {
                isa,
                code: String::new(),
            };
            let x = k.load("a", a, &a.lanes);
            let y = k.load("b", b, &b.lanes);
            let x_slot = inverse(&a.lanes);
            let outs = emit_bilinear(isa, &mut k.code, "o", &terms, &x, &x_slot, &y);
            kernels.push((isa, store(isa, &o.name.to_string(), &outs, k.code)));
        }
        Some(self.finish_kernels(&name, a, b, o, kernels))
    }

    /// Records the kernels (per instruction set) and returns the dispatch.
    fn finish_kernels(
        &mut self,
        name: &str,
        a: &TypeModel,
        b: &TypeModel,
        o: &TypeModel,
        kernels: Vec<(Isa, String)>,
    ) -> String {
        let (an, bn, on) = (&a.name, &b.name, &o.name);
        let avx = kernels.iter().any(|k| k.0 == Isa::AvxF64);
        for (isa, body) in kernels {
            let e = isa.elem();
            let cfg = match isa {
                Isa::AvxF64 => "#[cfg(target_feature = \"avx2\")] ",
                Isa::SseF64 if avx => "#[cfg(not(target_feature = \"avx2\"))] ",
                _ => "",
            };
            let code = if isa.x86() {
                &mut self.simd_x86
            } else {
                &mut self.simd_neon
            };
            let _ = writeln!(
                code,
                "{cfg}#[inline] pub(super) fn {name}_{e}(a: &{an}<{e}>, b: &{bn}<{e}>) -> {on}<{e}> {{ unsafe {{ {body} }} }}"
            );
        }
        let mut d = String::new();
        for e in ["f32", "f64"] {
            let _ = write!(
                d,
                "if let (Some(x), Some(y)) = (__simd_cast::<_, {an}<{e}>>(&a), __simd_cast::<_, {bn}<{e}>>(&b)) {{ if let Some(r) = __simd_cast::<{on}<{e}>, {on}<T>>(&__simd::{name}_{e}(&x, &y)) {{ return r; }} }} "
            );
        }
        format!("#[cfg(any(target_arch = \"x86_64\", all(target_arch = \"aarch64\", target_feature = \"neon\")))] {{ {d}}}")
    }

    /// The `__simd` modules (one per architecture) and the cast helper, if any kernel
    /// was emitted.
    pub(super) fn simd_modules(&mut self) -> String {
        if self.simd_x86.is_empty() {
            return String::new();
        }
        let x86 = std::mem::take(&mut self.simd_x86);
        let neon = std::mem::take(&mut self.simd_neon);
        format!(
            r#"
/// `Some(x)` as a `Y` when `X` is `Y` (decided at compile time): the dispatch of the
/// `#[simd]` kernels on the scalar type.
#[inline(always)]
fn __simd_cast<X: 'static, Y: 'static + Copy>(x: &X) -> Option<Y> {{ (x as &dyn ::core::any::Any).downcast_ref::<Y>().copied() }}
#[cfg(target_arch = "x86_64")]
#[doc(hidden)]
#[allow(unsafe_code, unused_unsafe, unused_variables, unused_mut, non_snake_case, dead_code, clippy::all)]
mod __simd {{
    use super::*;
    use ::core::arch::x86_64::*;
    mod h_ps {{ use ::core::arch::x86_64::*; {hps} }}
    mod h_pd {{ use ::core::arch::x86_64::*; {hpd} }}
    #[cfg(target_feature = "avx2")]
    mod h_pd4 {{ use ::core::arch::x86_64::*; {hpd4} }}
    use h_ps::*;
    use h_pd::*;
    #[cfg(target_feature = "avx2")]
    use h_pd4::*;
    {x86}
}}
#[cfg(all(target_arch = "aarch64", target_feature = "neon"))]
#[doc(hidden)]
#[allow(unsafe_code, unused_unsafe, unused_variables, unused_mut, non_snake_case, dead_code, clippy::all)]
mod __simd {{
    use super::*;
    use ::core::arch::aarch64::*;
    mod h_f32 {{ use ::core::arch::aarch64::*; {hn32} }}
    mod h_f64 {{ use ::core::arch::aarch64::*; {hn64} }}
    use h_f32::*;
    use h_f64::*;
    {neon}
}}
"#,
            hps = helpers(Isa::SseF32),
            hpd = helpers(Isa::SseF64),
            hpd4 = helpers(Isa::AvxF64),
            hn32 = helpers(Isa::NeonF32),
            hn64 = helpers(Isa::NeonF64),
        )
    }
}

/// `inv[field] = slot` for an order `slot -> field`.
fn inverse(order: &[usize]) -> Vec<usize> {
    let mut inv = vec![0; order.len()];
    for (s, &f) in order.iter().enumerate() {
        inv[f] = s;
    }
    inv
}

/// The kernel body: `code`, then the registers stored into a value of type `name`.
fn store(isa: Isa, name: &str, outs: &[String], code: String) -> String {
    let (w, e) = (isa.width(), isa.elem());
    let mut s = code.replace('\n', " ");
    let _ = write!(
        s,
        "let mut out = ::core::mem::MaybeUninit::<{name}<{e}>>::uninit(); let po = out.as_mut_ptr() as *mut {e}; "
    );
    for (g, r) in outs.iter().enumerate() {
        let _ = write!(
            s,
            "unsafe {{ store_{}(po.add({}), {r}); }} ",
            isa.suffix(),
            g * w
        );
    }
    s.push_str("unsafe { out.assume_init() }");
    s
}
