//! The instruction sets of the `#[simd]` kernels: register types, the lane operations
//! each kernel's code is written with, and the helpers emitted once per module.

use ga_core::basis::Rational;

/// The instruction sets kernels are written for.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Isa {
    /// x86_64 SSE2, `f32×4`.
    SseF32,
    /// x86_64 SSE2, `f64×2`.
    SseF64,
    /// x86_64 AVX2, `f64×4`.
    AvxF64,
    /// aarch64 NEON, `f32×4`.
    NeonF32,
    /// aarch64 NEON, `f64×2`.
    NeonF64,
}

impl Isa {
    pub(super) fn width(self) -> usize {
        match self {
            Isa::SseF64 | Isa::NeonF64 => 2,
            _ => 4,
        }
    }

    pub(super) fn elem(self) -> &'static str {
        match self {
            Isa::SseF32 | Isa::NeonF32 => "f32",
            _ => "f64",
        }
    }

    pub(super) fn reg(self) -> &'static str {
        match self {
            Isa::SseF32 => "__m128",
            Isa::SseF64 => "__m128d",
            Isa::AvxF64 => "__m256d",
            Isa::NeonF32 => "float32x4_t",
            Isa::NeonF64 => "float64x2_t",
        }
    }

    /// The helper suffix (`madd_{s}`, `lane_{s}`, …) of this register type.
    pub(super) fn suffix(self) -> &'static str {
        match self {
            Isa::SseF32 => "ps",
            Isa::SseF64 => "pd",
            Isa::AvxF64 => "pd4",
            Isa::NeonF32 => "f32",
            Isa::NeonF64 => "f64",
        }
    }

    pub(super) fn x86(self) -> bool {
        matches!(self, Isa::SseF32 | Isa::SseF64 | Isa::AvxF64)
    }

    /// A register from lane values (expressions of the element type), lane 0 first.
    pub(super) fn set(self, lanes: &[String]) -> String {
        let s = self.suffix();
        format!("set_{s}([{}])", lanes.join(", "))
    }

    pub(super) fn mul(self, x: &str, y: &str) -> String {
        format!("mul_{}({x}, {y})", self.suffix())
    }

    /// A permutation of one register: lane `l` of the result is lane `p[l]` of `x`.
    pub(super) fn perm1(self, x: &str, p: &[usize]) -> String {
        if p.iter().enumerate().all(|(l, &s)| l == s) {
            return x.to_string();
        }
        match self {
            Isa::SseF32 => format!("_mm_shuffle_ps({x}, {x}, {})", imm4(p)),
            Isa::SseF64 => format!("_mm_shuffle_pd({x}, {x}, {})", p[0] | (p[1] << 1)),
            Isa::AvxF64 => format!("_mm256_permute4x64_pd({x}, {})", imm4(p)),
            Isa::NeonF32 | Isa::NeonF64 => {
                let lanes: Vec<String> = p.iter().map(|&s| self.lane(x, s)).collect();
                self.set(&lanes)
            }
        }
    }

    /// Lane `l` of `x` broadcast to every lane.
    pub(super) fn splat(self, x: &str, l: usize) -> String {
        match self {
            Isa::NeonF32 => format!("vdupq_laneq_f32::<{l}>({x})"),
            Isa::NeonF64 => format!("vdupq_laneq_f64::<{l}>({x})"),
            _ => self.perm1(x, &vec![l; self.width()]),
        }
    }

    /// Two registers mixed in one instruction, when the instruction set has one for
    /// this pattern: lane `l` of the result is `src[l]`, `(register, lane)`.
    pub(super) fn perm2(self, regs: &[String], src: &[(usize, usize)]) -> Option<String> {
        match self {
            Isa::SseF32 => {
                let (x, y) = (src[0].0, src[2].0);
                if src[1].0 != x || src[3].0 != y {
                    return None;
                }
                let p: Vec<usize> = src.iter().map(|s| s.1).collect();
                Some(format!(
                    "_mm_shuffle_ps({}, {}, {})",
                    regs[x],
                    regs[y],
                    imm4(&p)
                ))
            }
            Isa::SseF64 => Some(format!(
                "_mm_shuffle_pd({}, {}, {})",
                regs[src[0].0],
                regs[src[1].0],
                src[0].1 | (src[1].1 << 1)
            )),
            _ => None,
        }
    }

    pub(super) fn lane(self, x: &str, l: usize) -> String {
        format!("lane_{}({x}, {l})", self.suffix())
    }

    /// `x` with the sign of the lanes where `neg` is set flipped.
    pub(super) fn flip(self, x: &str, neg: &[bool]) -> String {
        let bits: Vec<String> = neg
            .iter()
            .map(|&n| if n { "true" } else { "false" }.to_string())
            .collect();
        format!("flip_{}({x}, [{}])", self.suffix(), bits.join(", "))
    }
}

/// The `_mm_shuffle_ps` immediate selecting lanes `p` (lane 0 in the low bits).
pub(super) fn imm4(p: &[usize]) -> usize {
    p[0] | (p[1] << 2) | (p[2] << 4) | (p[3] << 6)
}

pub(super) fn literal(isa: Isa, c: &Rational) -> String {
    let e = isa.elem();
    if c.is_integer() {
        format!("({}{e})", c.numer())
    } else {
        format!("({}{e} / {}{e})", c.numer(), c.denom())
    }
}

pub(super) fn constants(isa: Isa, c: &[Rational]) -> String {
    let vals: Vec<String> = c.iter().map(|c| literal(isa, c)).collect();
    isa.set(&vals)
}

/// The helpers every kernel of one instruction set uses.
pub(super) fn helpers(isa: Isa) -> String {
    let (s, e, r, w) = (isa.suffix(), isa.elem(), isa.reg(), isa.width());
    let body = match isa {
        Isa::SseF32 => format!(
            "#[inline(always)] pub(super) fn set_{s}(l: [f32; 4]) -> {r} {{ unsafe {{ _mm_set_ps(l[3], l[2], l[1], l[0]) }} }}
#[inline(always)] pub(super) fn mul_{s}(a: {r}, b: {r}) -> {r} {{ unsafe {{ _mm_mul_ps(a, b) }} }}
#[cfg(target_feature = \"fma\")] #[inline(always)] pub(super) fn madd_{s}(a: {r}, b: {r}, c: {r}) -> {r} {{ unsafe {{ _mm_fmadd_ps(a, b, c) }} }}
#[cfg(not(target_feature = \"fma\"))] #[inline(always)] pub(super) fn madd_{s}(a: {r}, b: {r}, c: {r}) -> {r} {{ unsafe {{ _mm_add_ps(c, _mm_mul_ps(a, b)) }} }}
#[inline(always)] pub(super) fn flip_{s}(a: {r}, n: [bool; 4]) -> {r} {{ let m = |b: bool| if b {{ i32::MIN }} else {{ 0 }}; unsafe {{ _mm_xor_ps(a, _mm_castsi128_ps(_mm_set_epi32(m(n[3]), m(n[2]), m(n[1]), m(n[0])))) }} }}
#[inline(always)] pub(super) fn lane_{s}(a: {r}, l: usize) -> f32 {{ let v: [f32; 4] = unsafe {{ ::core::mem::transmute(a) }}; v[l] }}
#[inline(always)] pub(super) unsafe fn load_{s}(p: *const f32) -> {r} {{ unsafe {{ _mm_load_ps(p) }} }}
#[inline(always)] pub(super) unsafe fn store_{s}(p: *mut f32, v: {r}) {{ unsafe {{ _mm_store_ps(p, v) }} }}"
        ),
        Isa::SseF64 => format!(
            "#[inline(always)] pub(super) fn set_{s}(l: [f64; 2]) -> {r} {{ unsafe {{ _mm_set_pd(l[1], l[0]) }} }}
#[inline(always)] pub(super) fn mul_{s}(a: {r}, b: {r}) -> {r} {{ unsafe {{ _mm_mul_pd(a, b) }} }}
#[cfg(target_feature = \"fma\")] #[inline(always)] pub(super) fn madd_{s}(a: {r}, b: {r}, c: {r}) -> {r} {{ unsafe {{ _mm_fmadd_pd(a, b, c) }} }}
#[cfg(not(target_feature = \"fma\"))] #[inline(always)] pub(super) fn madd_{s}(a: {r}, b: {r}, c: {r}) -> {r} {{ unsafe {{ _mm_add_pd(c, _mm_mul_pd(a, b)) }} }}
#[inline(always)] pub(super) fn flip_{s}(a: {r}, n: [bool; 2]) -> {r} {{ let m = |b: bool| if b {{ i64::MIN }} else {{ 0 }}; unsafe {{ _mm_xor_pd(a, _mm_castsi128_pd(_mm_set_epi64x(m(n[1]), m(n[0])))) }} }}
#[inline(always)] pub(super) fn lane_{s}(a: {r}, l: usize) -> f64 {{ let v: [f64; 2] = unsafe {{ ::core::mem::transmute(a) }}; v[l] }}
#[inline(always)] pub(super) unsafe fn load_{s}(p: *const f64) -> {r} {{ unsafe {{ _mm_load_pd(p) }} }}
#[inline(always)] pub(super) unsafe fn store_{s}(p: *mut f64, v: {r}) {{ unsafe {{ _mm_store_pd(p, v) }} }}"
        ),
        Isa::AvxF64 => format!(
            "#[inline(always)] pub(super) fn set_{s}(l: [f64; 4]) -> {r} {{ unsafe {{ _mm256_set_pd(l[3], l[2], l[1], l[0]) }} }}
#[inline(always)] pub(super) fn mul_{s}(a: {r}, b: {r}) -> {r} {{ unsafe {{ _mm256_mul_pd(a, b) }} }}
#[cfg(target_feature = \"fma\")] #[inline(always)] pub(super) fn madd_{s}(a: {r}, b: {r}, c: {r}) -> {r} {{ unsafe {{ _mm256_fmadd_pd(a, b, c) }} }}
#[cfg(not(target_feature = \"fma\"))] #[inline(always)] pub(super) fn madd_{s}(a: {r}, b: {r}, c: {r}) -> {r} {{ unsafe {{ _mm256_add_pd(c, _mm256_mul_pd(a, b)) }} }}
#[inline(always)] pub(super) fn flip_{s}(a: {r}, n: [bool; 4]) -> {r} {{ let m = |b: bool| if b {{ i64::MIN }} else {{ 0 }}; unsafe {{ _mm256_xor_pd(a, _mm256_castsi256_pd(_mm256_set_epi64x(m(n[3]), m(n[2]), m(n[1]), m(n[0])))) }} }}
#[inline(always)] pub(super) fn lane_{s}(a: {r}, l: usize) -> f64 {{ let v: [f64; 4] = unsafe {{ ::core::mem::transmute(a) }}; v[l] }}
#[inline(always)] pub(super) unsafe fn load_{s}(p: *const f64) -> {r} {{ unsafe {{ _mm256_loadu_pd(p) }} }}
#[inline(always)] pub(super) unsafe fn store_{s}(p: *mut f64, v: {r}) {{ unsafe {{ _mm256_storeu_pd(p, v) }} }}"
        ),
        Isa::NeonF32 | Isa::NeonF64 => {
            let u = if isa == Isa::NeonF32 { "u32" } else { "u64" };
            let q = if isa == Isa::NeonF32 { "f32" } else { "f64" };
            let uq = if isa == Isa::NeonF32 { "u32" } else { "u64" };
            format!(
                "#[inline(always)] pub(super) fn set_{s}(l: [{e}; {w}]) -> {r} {{ unsafe {{ vld1q_{q}(l.as_ptr()) }} }}
#[inline(always)] pub(super) fn mul_{s}(a: {r}, b: {r}) -> {r} {{ unsafe {{ vmulq_{q}(a, b) }} }}
#[inline(always)] pub(super) fn madd_{s}(a: {r}, b: {r}, c: {r}) -> {r} {{ unsafe {{ vfmaq_{q}(c, a, b) }} }}
#[inline(always)] pub(super) fn flip_{s}(a: {r}, n: [bool; {w}]) -> {r} {{ let m: [{u}; {w}] = n.map(|b| if b {{ 1 << ({u}::BITS - 1) }} else {{ 0 }}); unsafe {{ vreinterpretq_{q}_{uq}(veorq_{uq}(vreinterpretq_{uq}_{q}(a), vld1q_{uq}(m.as_ptr()))) }} }}
#[inline(always)] pub(super) fn lane_{s}(a: {r}, l: usize) -> {e} {{ let v: [{e}; {w}] = unsafe {{ ::core::mem::transmute(a) }}; v[l] }}
#[inline(always)] pub(super) unsafe fn load_{s}(p: *const {e}) -> {r} {{ unsafe {{ vld1q_{q}(p) }} }}
#[inline(always)] pub(super) unsafe fn store_{s}(p: *mut {e}, v: {r}) {{ unsafe {{ vst1q_{q}(p, v) }} }}"
            )
        }
    };
    format!("{body}\n")
}

pub(super) const ISAS: [Isa; 5] = [
    Isa::SseF32,
    Isa::SseF64,
    Isa::AvxF64,
    Isa::NeonF32,
    Isa::NeonF64,
];
