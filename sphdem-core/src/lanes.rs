//! Four neighbours per instruction where the build targets AVX, eight where it targets AVX-512:
//! the pair terms are written once over a scalar type [`Real`] and a vector type [`PairVector`],
//! and run either on one pair (f64 and the spatial [`Vector`]) or on several side by side
//! ([`F64x2`], [`F64x4`], `F64x8` and [`Lanes`], the same quantity for two, four or eight
//! neighbours). On x86-64 an [`F64x2`] is one 128-bit SSE2 register (SSE2 is part of the
//! architecture's baseline), an [`F64x4`] one 256-bit AVX register where the build targets AVX
//! (`.cargo/config.toml` builds for the building CPU), two [`F64x2`] elsewhere, and an `F64x8`
//! (built only where the build targets AVX-512 F and DQ) one 512-bit register. The pair sums
//! take their candidates a [`Group`] at a time: eight lanes with AVX-512, four elsewhere.
//!
//! The SPH pair sums take the candidates of a near list a group at a time and keep their sums
//! on the group's lanes, lane k summing candidates k, k + [`GROUP`], … in list order, the lanes
//! added at the end ([`Wide::sum`]); the cross-species sums (porosity, interpolation) take four
//! at a time and add them on two lanes, lanes 0 and 1 of each term, then 2 and 3 (`F64x2 +=
//! F64x4`). Either order depends on the neighbour lists only, so the sums are the same on any
//! number of threads and ranks. (The SPH sums of a build for AVX-512, eight lanes, and of one
//! without, four, differ in their last bits.)

use crate::vector::Vector;
use std::fmt::Debug;
use std::marker::PhantomData;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// A real number, or several processed by the same instructions (lane by lane).
pub trait Real:
    Copy
    + Debug
    + Default
    + Send
    + Sync
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + AddAssign
    + SubAssign
    + 'static
{
    /// The value `x` in every lane.
    fn splat(x: f64) -> Self;
    /// √x.
    fn sqrt(self) -> Self;
    /// |x|.
    fn abs(self) -> Self;
    /// `f` applied to every lane (for sin, cos, powi, ...).
    fn map(self, f: impl Fn(f64) -> f64) -> Self;
    /// `then` where x ≤ `limit`, `otherwise` elsewhere (both are evaluated).
    fn select_le(self, limit: f64, then: Self, otherwise: Self) -> Self;
    /// `then` where x < `limit`, `otherwise` elsewhere (both are evaluated).
    fn select_lt(self, limit: f64, then: Self, otherwise: Self) -> Self;
    /// The larger of x and y, by a plain comparison (y where x is NaN).
    fn larger(self, y: Self) -> Self;
    /// The smaller of x and y, by a plain comparison (y where x is NaN).
    fn smaller(self, y: Self) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        f(self)
    }
    #[inline(always)]
    fn select_le(self, limit: f64, then: Self, otherwise: Self) -> Self {
        if self <= limit {
            then
        } else {
            otherwise
        }
    }
    #[inline(always)]
    fn select_lt(self, limit: f64, then: Self, otherwise: Self) -> Self {
        if self < limit {
            then
        } else {
            otherwise
        }
    }
    #[inline(always)]
    fn larger(self, y: Self) -> Self {
        if self > y {
            self
        } else {
            y
        }
    }
    #[inline(always)]
    fn smaller(self, y: Self) -> Self {
        if self < y {
            self
        } else {
            y
        }
    }
}

/// Two f64 lanes in one SIMD register: SSE2 on x86-64 (part of the architecture's baseline), two
/// array lanes that the compiler vectorises elsewhere.
#[derive(Copy, Clone, Debug)]
pub struct F64x2(simd::Pair);

impl Default for F64x2 {
    #[inline(always)]
    fn default() -> Self {
        F64x2::splat(0.0)
    }
}

impl PartialEq for F64x2 {
    fn eq(&self, o: &Self) -> bool {
        self.lanes() == o.lanes()
    }
}

impl F64x2 {
    /// The lanes (a, b).
    #[inline(always)]
    pub fn new(a: f64, b: f64) -> Self {
        F64x2(simd::new(a, b))
    }
    /// Both lanes.
    #[inline(always)]
    pub fn lanes(self) -> [f64; 2] {
        simd::lanes(self.0)
    }
    /// Lane 0 + lane 1.
    #[inline(always)]
    pub fn sum(self) -> f64 {
        let [a, b] = self.lanes();
        a + b
    }
    /// The larger lane (plain comparison).
    #[inline(always)]
    pub fn largest(self) -> f64 {
        let [a, b] = self.lanes();
        a.larger(b)
    }
    /// Whether each lane is below the same lane of `y`.
    #[inline(always)]
    pub fn lanes_below(self, y: Self) -> [bool; 2] {
        simd::mask_lanes(simd::lt(self.0, y.0))
    }
    /// Lane by lane, `then` where this lane is below the same lane of `limit`, else `otherwise`.
    #[inline(always)]
    pub fn select_below(self, limit: Self, then: Self, otherwise: Self) -> Self {
        F64x2(simd::select(simd::lt(self.0, limit.0), then.0, otherwise.0))
    }
    /// The smaller lane (plain comparison).
    #[inline(always)]
    pub fn smallest(self) -> f64 {
        let [a, b] = self.lanes();
        a.smaller(b)
    }
}

/// The arithmetic of a lane type `$t` (a newtype over the lanes of module `$m`: a register, or
/// two of them): +, −, ×, ÷, × f64, negation, += and −=, each one operation of `$m` on all
/// lanes at once.
macro_rules! lane_arithmetic {
    ($t:ident, $m:ident) => {
        lane_arithmetic!(@binary $t, $m, Add add, Sub sub, Mul mul, Div div);
        impl Mul<f64> for $t {
            type Output = Self;
            #[inline(always)]
            fn mul(self, s: f64) -> Self {
                self * <$t as Real>::splat(s)
            }
        }
        impl Neg for $t {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                $t($m::neg(self.0))
            }
        }
        impl AddAssign for $t {
            #[inline(always)]
            fn add_assign(&mut self, o: Self) {
                *self = *self + o;
            }
        }
        impl SubAssign for $t {
            #[inline(always)]
            fn sub_assign(&mut self, o: Self) {
                *self = *self - o;
            }
        }
    };
    (@binary $t:ident, $m:ident, $($trait:ident $method:ident),*) => {$(
        impl $trait for $t {
            type Output = Self;
            #[inline(always)]
            fn $method(self, o: Self) -> Self {
                $t($m::$method(self.0, o.0))
            }
        }
    )*};
}
lane_arithmetic!(F64x2, simd);

impl Real for F64x2 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F64x2::new(x, x)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F64x2(simd::sqrt(self.0))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F64x2(simd::abs(self.0))
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let [a, b] = self.lanes();
        F64x2::new(f(a), f(b))
    }
    #[inline(always)]
    fn select_le(self, limit: f64, then: Self, otherwise: Self) -> Self {
        let mask = simd::le(self.0, simd::new(limit, limit));
        F64x2(simd::select(mask, then.0, otherwise.0))
    }
    #[inline(always)]
    fn select_lt(self, limit: f64, then: Self, otherwise: Self) -> Self {
        let mask = simd::lt(self.0, simd::new(limit, limit));
        F64x2(simd::select(mask, then.0, otherwise.0))
    }
    #[inline(always)]
    fn larger(self, y: Self) -> Self {
        F64x2(simd::larger(self.0, y.0))
    }
    #[inline(always)]
    fn smaller(self, y: Self) -> Self {
        F64x2(simd::smaller(self.0, y.0))
    }
}

#[cfg(not(target_arch = "x86_64"))]
use portable as simd;
/// The lane operations SSE2 and AVX share, one instruction each on a register of type `$reg`
/// (`$reg` and the intrinsics of one instruction set): add, sub, mul, div; `larger`, `smaller`
/// (MAXPD, MINPD: x where x > y, x < y, else y, so y where either is NaN); neg and abs (the
/// sign bit flipped, cleared); sqrt; select (`then` in the lanes of `mask`, `otherwise` in the
/// others).
#[cfg(target_arch = "x86_64")]
macro_rules! x86_lane_ops {
    ($reg:ty; $($name:ident = $intrinsic:ident),*; sqrt = $sqrt:ident, set1 = $set1:ident,
     xor = $xor:ident, and = $and:ident, andnot = $andnot:ident, or = $or:ident) => {
        $(
            #[inline(always)]
            pub fn $name(x: $reg, y: $reg) -> $reg {
                // SAFETY: the build targets the instruction set (SSE2 is the x86-64 baseline,
                // the AVX module is compiled only where the build targets AVX)
                unsafe { $intrinsic(x, y) }
            }
        )*
        #[inline(always)]
        pub fn neg(x: $reg) -> $reg {
            // SAFETY: as above
            unsafe { $xor(x, $set1(-0.0)) }
        }
        #[inline(always)]
        pub fn sqrt(x: $reg) -> $reg {
            // SAFETY: as above
            unsafe { $sqrt(x) }
        }
        #[inline(always)]
        pub fn abs(x: $reg) -> $reg {
            // SAFETY: as above
            unsafe { $andnot($set1(-0.0), x) }
        }
        #[inline(always)]
        pub fn select(mask: $reg, then: $reg, otherwise: $reg) -> $reg {
            // SAFETY: as above
            unsafe { $or($and(mask, then), $andnot(mask, otherwise)) }
        }
    };
}

/// The lane operations on x86-64: SSE2 intrinsics.
#[cfg(target_arch = "x86_64")]
use sse2 as simd;

#[cfg(target_arch = "x86_64")]
mod sse2 {
    use std::arch::x86_64::*;
    pub type Pair = __m128d;

    // `lt`, `le`: all ones in the lanes where x < y, x ≤ y
    x86_lane_ops!(Pair;
        add = _mm_add_pd, sub = _mm_sub_pd, mul = _mm_mul_pd, div = _mm_div_pd,
        lt = _mm_cmplt_pd, le = _mm_cmple_pd, larger = _mm_max_pd, smaller = _mm_min_pd;
        sqrt = _mm_sqrt_pd, set1 = _mm_set1_pd,
        xor = _mm_xor_pd, and = _mm_and_pd, andnot = _mm_andnot_pd, or = _mm_or_pd);

    #[inline(always)]
    pub fn new(a: f64, b: f64) -> Pair {
        // SAFETY: SSE2 (x86-64 baseline)
        unsafe { _mm_set_pd(b, a) }
    }
    #[inline(always)]
    pub fn lanes(x: Pair) -> [f64; 2] {
        // SAFETY: SSE2 (x86-64 baseline)
        unsafe { [_mm_cvtsd_f64(x), _mm_cvtsd_f64(_mm_unpackhi_pd(x, x))] }
    }
    /// The lanes of `mask` that are set.
    #[inline(always)]
    pub fn mask_lanes(mask: Pair) -> [bool; 2] {
        // SAFETY: SSE2 (x86-64 baseline)
        let bits = unsafe { _mm_movemask_pd(mask) };
        [bits & 1 != 0, bits & 2 != 0]
    }
}

/// The lane operations of a pair of `$elem`s (two f64 lanes, or two [`F64x2`] making four),
/// element by element: add, sub, mul, div, `larger`, `smaller`, neg, sqrt and abs, and the
/// private `zip(x, y, f)` they are made with (for the module's own comparisons).
#[cfg(any(test, not(all(target_arch = "x86_64", target_feature = "avx"))))]
macro_rules! pair_lane_ops {
    ($elem:ty) => {
        #[inline(always)]
        fn zip(x: [$elem; 2], y: [$elem; 2], f: impl Fn($elem, $elem) -> $elem) -> [$elem; 2] {
            [f(x[0], y[0]), f(x[1], y[1])]
        }
        #[inline(always)]
        pub fn add(x: [$elem; 2], y: [$elem; 2]) -> [$elem; 2] {
            zip(x, y, |a, b| a + b)
        }
        #[inline(always)]
        pub fn sub(x: [$elem; 2], y: [$elem; 2]) -> [$elem; 2] {
            zip(x, y, |a, b| a - b)
        }
        #[inline(always)]
        pub fn mul(x: [$elem; 2], y: [$elem; 2]) -> [$elem; 2] {
            zip(x, y, |a, b| a * b)
        }
        #[inline(always)]
        pub fn div(x: [$elem; 2], y: [$elem; 2]) -> [$elem; 2] {
            zip(x, y, |a, b| a / b)
        }
        #[inline(always)]
        pub fn larger(x: [$elem; 2], y: [$elem; 2]) -> [$elem; 2] {
            zip(x, y, $crate::lanes::Real::larger)
        }
        #[inline(always)]
        pub fn smaller(x: [$elem; 2], y: [$elem; 2]) -> [$elem; 2] {
            zip(x, y, $crate::lanes::Real::smaller)
        }
        #[inline(always)]
        pub fn neg(x: [$elem; 2]) -> [$elem; 2] {
            x.map(|a| -a)
        }
        #[inline(always)]
        pub fn sqrt(x: [$elem; 2]) -> [$elem; 2] {
            x.map($crate::lanes::Real::sqrt)
        }
        #[inline(always)]
        pub fn abs(x: [$elem; 2]) -> [$elem; 2] {
            x.map($crate::lanes::Real::abs)
        }
    };
}

/// The lane operations elsewhere: two array lanes, which the compiler vectorises where it can.
#[cfg(any(test, not(target_arch = "x86_64")))]
mod portable {
    pub type Pair = [f64; 2];

    pair_lane_ops!(f64);

    /// 1 in the lanes where x < y, as a mask for `select`.
    #[inline(always)]
    pub fn lt(x: Pair, y: Pair) -> Pair {
        zip(x, y, |a, b| f64::from(u8::from(a < b)))
    }
    /// 1 in the lanes where x ≤ y.
    #[inline(always)]
    pub fn le(x: Pair, y: Pair) -> Pair {
        zip(x, y, |a, b| f64::from(u8::from(a <= b)))
    }

    #[inline(always)]
    pub fn new(a: f64, b: f64) -> Pair {
        [a, b]
    }
    #[inline(always)]
    pub fn lanes(x: Pair) -> [f64; 2] {
        x
    }
    /// `then` in the lanes of `mask`, `otherwise` in the others.
    #[inline(always)]
    pub fn select(mask: Pair, then: Pair, otherwise: Pair) -> Pair {
        let pick = |k: usize| {
            if mask[k] != 0.0 {
                then[k]
            } else {
                otherwise[k]
            }
        };
        [pick(0), pick(1)]
    }
    /// The lanes of `mask` that are set.
    #[inline(always)]
    pub fn mask_lanes(mask: Pair) -> [bool; 2] {
        mask.map(|m| m != 0.0)
    }
}

/// Several f64 lanes processed by the same instructions: [`F64x2`] or [`F64x4`].
pub trait Wide: Real {
    /// The number of lanes.
    const N: usize;
    /// The lanes f(0), f(1), ….
    fn from_fn(f: impl Fn(usize) -> f64) -> Self;
    /// The lanes added: lane 0 + lane 1 for two, (lane 0 + lane 1) + (lane 2 + lane 3) for four.
    fn sum(self) -> f64;
    /// The largest lane (plain comparison).
    fn largest(self) -> f64;
    /// The smallest lane (plain comparison).
    fn smallest(self) -> f64;
    /// Lane by lane, `then` where this lane is below the same lane of `limit`, else `otherwise`.
    fn select_below(self, limit: Self, then: Self, otherwise: Self) -> Self;
    /// The columns of the first eight f64 of `N` rows, `N` the number of lanes: column d holds
    /// element d of each row, row k in lane k. Element by element, as [`Wide::from_fn`] of
    /// each column, unless a type has a transpose ([`F64x8`]: one load per row).
    #[inline(always)]
    fn columns8<const N: usize>(rows: [&[f64; 8]; N]) -> [Self; 8] {
        std::array::from_fn(|d| Self::from_fn(|k| rows[k][d]))
    }
}

impl Wide for F64x2 {
    const N: usize = 2;
    #[inline(always)]
    fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        F64x2::new(f(0), f(1))
    }
    #[inline(always)]
    fn sum(self) -> f64 {
        F64x2::sum(self)
    }
    #[inline(always)]
    fn largest(self) -> f64 {
        F64x2::largest(self)
    }
    #[inline(always)]
    fn smallest(self) -> f64 {
        F64x2::smallest(self)
    }
    #[inline(always)]
    fn select_below(self, limit: Self, then: Self, otherwise: Self) -> Self {
        F64x2::select_below(self, limit, then, otherwise)
    }
}

/// Four f64 lanes: one 256-bit AVX register where the build targets AVX, two [`F64x2`]
/// elsewhere (the same results, lane by lane).
#[derive(Copy, Clone, Debug)]
pub struct F64x4(quad::Quad);

impl Default for F64x4 {
    #[inline(always)]
    fn default() -> Self {
        F64x4::splat(0.0)
    }
}

impl F64x4 {
    /// The lanes.
    #[inline(always)]
    pub fn lanes(self) -> [f64; 4] {
        quad::lanes(self.0)
    }
    /// Lanes 0 and 1, and lanes 2 and 3.
    #[inline(always)]
    pub fn halves(self) -> [F64x2; 2] {
        quad::halves(self.0)
    }
    /// Whether each lane is below the same lane of `y`.
    #[inline(always)]
    pub fn lanes_below(self, y: Self) -> [bool; 4] {
        quad::mask_lanes(quad::lt(self.0, y.0))
    }
    /// The columns of four rows of four: column d holds element d of each row, row k in lane
    /// k (four loads and eight shuffles with AVX, where gathering element by element takes
    /// sixteen loads and twelve inserts).
    #[inline(always)]
    pub fn columns(rows: [&[f64; 4]; 4]) -> [F64x4; 4] {
        quad::columns(rows).map(F64x4)
    }
}

/// A sum over four lanes kept on two: lanes 0 and 1 of the terms are added first, then lanes 2
/// and 3, so that candidates taken four at a time reach each of the two lanes in the order two
/// at a time gives (candidates 0, 2, 4, … on lane 0), bit for bit.
impl AddAssign<F64x4> for F64x2 {
    #[inline(always)]
    fn add_assign(&mut self, o: F64x4) {
        let [lo, hi] = o.halves();
        *self += lo;
        *self += hi;
    }
}
/// As the sum ([`F64x2`]'s `AddAssign<F64x4>`).
impl SubAssign<F64x4> for F64x2 {
    #[inline(always)]
    fn sub_assign(&mut self, o: F64x4) {
        let [lo, hi] = o.halves();
        *self -= lo;
        *self -= hi;
    }
}

lane_arithmetic!(F64x4, quad);

impl Real for F64x4 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F64x4(quad::new([x; 4]))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F64x4(quad::sqrt(self.0))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F64x4(quad::abs(self.0))
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        F64x4(quad::new(self.lanes().map(f)))
    }
    #[inline(always)]
    fn select_le(self, limit: f64, then: Self, otherwise: Self) -> Self {
        let mask = quad::le(self.0, F64x4::splat(limit).0);
        F64x4(quad::select(mask, then.0, otherwise.0))
    }
    #[inline(always)]
    fn select_lt(self, limit: f64, then: Self, otherwise: Self) -> Self {
        self.select_below(F64x4::splat(limit), then, otherwise)
    }
    #[inline(always)]
    fn larger(self, y: Self) -> Self {
        F64x4(quad::larger(self.0, y.0))
    }
    #[inline(always)]
    fn smaller(self, y: Self) -> Self {
        F64x4(quad::smaller(self.0, y.0))
    }
}

impl Wide for F64x4 {
    const N: usize = 4;
    #[inline(always)]
    fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        F64x4(quad::new([f(0), f(1), f(2), f(3)]))
    }
    #[inline(always)]
    fn sum(self) -> f64 {
        let [a, b, c, d] = self.lanes();
        (a + b) + (c + d)
    }
    #[inline(always)]
    fn largest(self) -> f64 {
        let [a, b, c, d] = self.lanes();
        a.larger(b).larger(c.larger(d))
    }
    #[inline(always)]
    fn smallest(self) -> f64 {
        let [a, b, c, d] = self.lanes();
        a.smaller(b).smaller(c.smaller(d))
    }
    #[inline(always)]
    fn select_below(self, limit: Self, then: Self, otherwise: Self) -> Self {
        F64x4(quad::select(quad::lt(self.0, limit.0), then.0, otherwise.0))
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
use quad_pairs as quad;

/// The four-lane operations with AVX: one instruction each.
#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
mod quad {
    use std::arch::x86_64::*;
    pub type Quad = __m256d;

    x86_lane_ops!(Quad;
        add = _mm256_add_pd, sub = _mm256_sub_pd, mul = _mm256_mul_pd, div = _mm256_div_pd,
        larger = _mm256_max_pd, smaller = _mm256_min_pd;
        sqrt = _mm256_sqrt_pd, set1 = _mm256_set1_pd,
        xor = _mm256_xor_pd, and = _mm256_and_pd, andnot = _mm256_andnot_pd, or = _mm256_or_pd);

    /// All ones in the lanes where x < y (as SSE2's CMPLTPD).
    #[inline(always)]
    pub fn lt(x: Quad, y: Quad) -> Quad {
        // SAFETY: the build targets AVX
        unsafe { _mm256_cmp_pd::<_CMP_LT_OS>(x, y) }
    }
    /// All ones in the lanes where x ≤ y (as SSE2's CMPLEPD).
    #[inline(always)]
    pub fn le(x: Quad, y: Quad) -> Quad {
        // SAFETY: the build targets AVX
        unsafe { _mm256_cmp_pd::<_CMP_LE_OS>(x, y) }
    }
    #[inline(always)]
    pub fn new(x: [f64; 4]) -> Quad {
        // SAFETY: the build targets AVX
        unsafe { _mm256_set_pd(x[3], x[2], x[1], x[0]) }
    }
    #[inline(always)]
    pub fn columns(rows: [&[f64; 4]; 4]) -> [Quad; 4] {
        // SAFETY: the build targets AVX; each row holds four f64
        unsafe {
            let [r0, r1, r2, r3] = rows.map(|r| _mm256_loadu_pd(r.as_ptr()));
            // [r0₀ r1₀ r0₂ r1₂], [r0₁ r1₁ r0₃ r1₃], and the same of rows 2 and 3
            let (t0, t1) = (_mm256_unpacklo_pd(r0, r1), _mm256_unpackhi_pd(r0, r1));
            let (t2, t3) = (_mm256_unpacklo_pd(r2, r3), _mm256_unpackhi_pd(r2, r3));
            [
                _mm256_permute2f128_pd::<0x20>(t0, t2),
                _mm256_permute2f128_pd::<0x20>(t1, t3),
                _mm256_permute2f128_pd::<0x31>(t0, t2),
                _mm256_permute2f128_pd::<0x31>(t1, t3),
            ]
        }
    }
    #[inline(always)]
    pub fn halves(x: Quad) -> [super::F64x2; 2] {
        // SAFETY: the build targets AVX
        unsafe {
            [
                super::F64x2(_mm256_castpd256_pd128(x)),
                super::F64x2(_mm256_extractf128_pd::<1>(x)),
            ]
        }
    }
    #[inline(always)]
    pub fn lanes(x: Quad) -> [f64; 4] {
        let mut out = [0.0; 4];
        // SAFETY: the build targets AVX; `out` holds four f64
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), x) };
        out
    }
    /// The lanes of `mask` that are set.
    #[inline(always)]
    pub fn mask_lanes(mask: Quad) -> [bool; 4] {
        // SAFETY: the build targets AVX
        let bits = unsafe { _mm256_movemask_pd(mask) };
        [0, 1, 2, 3].map(|k| bits & (1 << k) != 0)
    }
}

/// The four-lane operations without AVX: two [`F64x2`].
#[cfg(any(test, not(all(target_arch = "x86_64", target_feature = "avx"))))]
mod quad_pairs {
    use super::F64x2;
    pub type Quad = [F64x2; 2];

    pair_lane_ops!(F64x2);

    /// All ones in the lanes where x < y.
    #[inline(always)]
    pub fn lt(x: Quad, y: Quad) -> Quad {
        zip(x, y, |a, b| F64x2(super::simd::lt(a.0, b.0)))
    }
    /// All ones in the lanes where x ≤ y.
    #[inline(always)]
    pub fn le(x: Quad, y: Quad) -> Quad {
        zip(x, y, |a, b| F64x2(super::simd::le(a.0, b.0)))
    }
    #[inline(always)]
    pub fn new(x: [f64; 4]) -> Quad {
        [F64x2::new(x[0], x[1]), F64x2::new(x[2], x[3])]
    }
    #[inline(always)]
    pub fn columns(rows: [&[f64; 4]; 4]) -> [Quad; 4] {
        [0, 1, 2, 3].map(|d| new([0, 1, 2, 3].map(|k| rows[k][d])))
    }
    #[inline(always)]
    pub fn halves(x: Quad) -> [F64x2; 2] {
        x
    }
    #[inline(always)]
    pub fn lanes(x: Quad) -> [f64; 4] {
        let ([a, b], [c, d]) = (x[0].lanes(), x[1].lanes());
        [a, b, c, d]
    }
    /// `then` in the lanes of `mask`, `otherwise` in the others.
    #[inline(always)]
    pub fn select(mask: Quad, then: Quad, otherwise: Quad) -> Quad {
        [0, 1].map(|k| F64x2(super::simd::select(mask[k].0, then[k].0, otherwise[k].0)))
    }
    /// The lanes of `mask` that are set.
    #[inline(always)]
    pub fn mask_lanes(mask: Quad) -> [bool; 4] {
        let [lo, hi] = mask.map(|m| super::simd::mask_lanes(m.0));
        [lo[0], lo[1], hi[0], hi[1]]
    }
}

/// `$agrees(lane, alone)` for every operation of [`Real`]: the operation on lanes against the
/// same operation on f64 (the lane tests of each width).
#[cfg(test)]
macro_rules! every_real_operation {
    ($agrees:ident) => {
        $agrees(|x, y| x + y, |x, y| x + y);
        $agrees(|x, y| x - y, |x, y| x - y);
        $agrees(|x, y| x * y, |x, y| x * y);
        $agrees(|x, y| x / y, |x, y| x / y);
        $agrees(|x, _| -x, |x, _| -x);
        $agrees(|x, _| x.sqrt(), |x, _| x.sqrt());
        $agrees(|x, _| x.abs(), |x, _| x.abs());
        $agrees(|x, y| x.larger(y), |x, y| x.larger(y));
        $agrees(|x, y| x.smaller(y), |x, y| x.smaller(y));
        $agrees(|x, y| x.select_le(1.5, x, y), |x, y| x.select_le(1.5, x, y));
        $agrees(|x, y| x.select_lt(1.5, x, y), |x, y| x.select_lt(1.5, x, y));
        $agrees(|x, _| x.map(f64::cos), |x, _| x.cos());
    };
}

/// The lanes of the pair sums' groups: eight ([`F64x8`], one AVX-512 register) where the build
/// targets AVX-512 (F and DQ), four ([`F64x4`]) elsewhere. The sums keep them on two lanes
/// (`F64x2 += Group`), so the results are the same, bit for bit, whichever it is.
#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx512f",
    target_feature = "avx512dq"
))]
pub type Group = F64x8;
/// The lanes of the pair sums' groups (see the AVX-512 build's [`Group`]): four here.
#[cfg(not(all(
    target_arch = "x86_64",
    target_feature = "avx512f",
    target_feature = "avx512dq"
)))]
pub type Group = F64x4;
/// The number of lanes of a [`Group`]: candidates per group of the pair sums.
pub const GROUP: usize = <Group as Wide>::N;

/// Eight f64 lanes in one 512-bit AVX-512 register (built only where the build targets AVX-512
/// F and DQ; [`Group`] is then this type).
#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx512f",
    target_feature = "avx512dq"
))]
pub use octo::F64x8;

#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx512f",
    target_feature = "avx512dq"
))]
mod octo {
    use super::{F64x4, Real, Wide};
    use std::arch::x86_64::*;
    use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

    /// Eight f64 lanes: one `__m512d`.
    #[derive(Copy, Clone, Debug)]
    pub struct F64x8(__m512d);

    impl Default for F64x8 {
        #[inline(always)]
        fn default() -> Self {
            F64x8::splat(0.0)
        }
    }

    /// The one-instruction operations on a `__m512d` (the module is compiled only where the build
    /// targets AVX-512 F and DQ): add, sub, mul, div; `larger`, `smaller` (VMAXPD, VMINPD: x
    /// where x > y, x < y, else y, as SSE2's); neg (the sign bit flipped, DQ's VXORPD).
    macro_rules! octo_ops {
        ($($name:ident = $intrinsic:ident),*) => {$(
            #[inline(always)]
            fn $name(x: __m512d, y: __m512d) -> __m512d {
                // SAFETY: the build targets AVX-512 F and DQ
                unsafe { $intrinsic(x, y) }
            }
        )*};
    }
    octo_ops!(
        add = _mm512_add_pd,
        sub = _mm512_sub_pd,
        mul = _mm512_mul_pd,
        div = _mm512_div_pd,
        max = _mm512_max_pd,
        min = _mm512_min_pd,
        xor = _mm512_xor_pd
    );

    /// `then` in the lanes where x < y (`LE`: x ≤ y), `otherwise` in the others.
    #[inline(always)]
    fn select<const LE: bool>(
        x: __m512d,
        y: __m512d,
        then: __m512d,
        otherwise: __m512d,
    ) -> __m512d {
        // SAFETY: the build targets AVX-512 F
        unsafe {
            let mask = if LE {
                _mm512_cmp_pd_mask::<_CMP_LE_OS>(x, y)
            } else {
                _mm512_cmp_pd_mask::<_CMP_LT_OS>(x, y)
            };
            _mm512_mask_blend_pd(mask, otherwise, then)
        }
    }

    impl F64x8 {
        /// The lanes.
        #[inline(always)]
        pub fn lanes(self) -> [f64; 8] {
            let mut out = [0.0; 8];
            // SAFETY: the build targets AVX-512 F; `out` holds eight f64
            unsafe { _mm512_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        /// The columns of eight rows of eight: column d holds element d of each row, row k in
        /// lane k (eight loads and 24 shuffles, where gathering element by element takes 64
        /// loads and 56 inserts).
        #[inline(always)]
        pub fn columns(rows: [&[f64; 8]; 8]) -> [F64x8; 8] {
            // SAFETY: the build targets AVX-512 F; each row holds eight f64
            unsafe {
                let r = rows.map(|r| _mm512_loadu_pd(r.as_ptr()));
                // rows 2i and 2i + 1 interleaved: the even elements of both, then the odd ones
                let [(t0, t1), (t2, t3), (t4, t5), (t6, t7)] = [0, 2, 4, 6].map(|i| {
                    (
                        _mm512_unpacklo_pd(r[i], r[i + 1]),
                        _mm512_unpackhi_pd(r[i], r[i + 1]),
                    )
                });
                // 128-bit blocks 0 and 2 (or 1 and 3) of x, then those of y
                const EVEN: i32 = 0b10_00_10_00;
                const ODD: i32 = 0b11_01_11_01;
                let even = |x, y| _mm512_shuffle_f64x2::<EVEN>(x, y);
                let odd = |x, y| _mm512_shuffle_f64x2::<ODD>(x, y);
                // [d of rows 0, 1 | d + 4 of rows 0, 1 | d of rows 2, 3 | d + 4 of rows 2, 3]
                let (u0, u1, u2, u3) = (even(t0, t2), odd(t0, t2), even(t1, t3), odd(t1, t3));
                let (u4, u5, u6, u7) = (even(t4, t6), odd(t4, t6), even(t5, t7), odd(t5, t7));
                [
                    even(u0, u4),
                    even(u2, u6),
                    even(u1, u5),
                    even(u3, u7),
                    odd(u0, u4),
                    odd(u2, u6),
                    odd(u1, u5),
                    odd(u3, u7),
                ]
                .map(F64x8)
            }
        }
        /// Lanes 0 to 3, and lanes 4 to 7.
        #[inline(always)]
        pub fn halves(self) -> [F64x4; 2] {
            // SAFETY: the build targets AVX-512 F
            let [lo, hi] = unsafe {
                [
                    _mm512_castpd512_pd256(self.0),
                    _mm512_extractf64x4_pd::<1>(self.0),
                ]
            };
            [F64x4(lo), F64x4(hi)]
        }
    }

    macro_rules! octo_arithmetic {
        ($($trait:ident $method:ident $op:ident),*) => {$(
            impl $trait for F64x8 {
                type Output = Self;
                #[inline(always)]
                fn $method(self, o: Self) -> Self {
                    F64x8($op(self.0, o.0))
                }
            }
        )*};
    }
    octo_arithmetic!(Add add add, Sub sub sub, Mul mul mul, Div div div);
    impl Mul<f64> for F64x8 {
        type Output = Self;
        #[inline(always)]
        fn mul(self, s: f64) -> Self {
            self * F64x8::splat(s)
        }
    }
    impl Neg for F64x8 {
        type Output = Self;
        #[inline(always)]
        fn neg(self) -> Self {
            F64x8(xor(self.0, F64x8::splat(-0.0).0))
        }
    }
    impl AddAssign for F64x8 {
        #[inline(always)]
        fn add_assign(&mut self, o: Self) {
            *self = *self + o;
        }
    }
    impl SubAssign for F64x8 {
        #[inline(always)]
        fn sub_assign(&mut self, o: Self) {
            *self = *self - o;
        }
    }

    impl Real for F64x8 {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            // SAFETY: the build targets AVX-512 F
            F64x8(unsafe { _mm512_set1_pd(x) })
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            // SAFETY: the build targets AVX-512 F
            F64x8(unsafe { _mm512_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            // SAFETY: the build targets AVX-512 F
            F64x8(unsafe { _mm512_abs_pd(self.0) })
        }
        #[inline(always)]
        fn map(self, f: impl Fn(f64) -> f64) -> Self {
            let x = self.lanes().map(f);
            F64x8::from_fn(|k| x[k])
        }
        #[inline(always)]
        fn select_le(self, limit: f64, then: Self, otherwise: Self) -> Self {
            F64x8(select::<true>(
                self.0,
                F64x8::splat(limit).0,
                then.0,
                otherwise.0,
            ))
        }
        #[inline(always)]
        fn select_lt(self, limit: f64, then: Self, otherwise: Self) -> Self {
            self.select_below(F64x8::splat(limit), then, otherwise)
        }
        #[inline(always)]
        fn larger(self, y: Self) -> Self {
            F64x8(max(self.0, y.0))
        }
        #[inline(always)]
        fn smaller(self, y: Self) -> Self {
            F64x8(min(self.0, y.0))
        }
    }

    impl Wide for F64x8 {
        const N: usize = 8;
        #[inline(always)]
        fn from_fn(f: impl Fn(usize) -> f64) -> Self {
            // SAFETY: the build targets AVX-512 F
            F64x8(unsafe { _mm512_setr_pd(f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7)) })
        }
        /// The halves' sums added: ((0 + 1) + (2 + 3)) + ((4 + 5) + (6 + 7)).
        #[inline(always)]
        fn sum(self) -> f64 {
            let [lo, hi] = self.halves();
            lo.sum() + hi.sum()
        }
        #[inline(always)]
        fn largest(self) -> f64 {
            let [lo, hi] = self.halves();
            lo.largest().larger(hi.largest())
        }
        #[inline(always)]
        fn smallest(self) -> f64 {
            let [lo, hi] = self.halves();
            lo.smallest().smaller(hi.smallest())
        }
        #[inline(always)]
        fn select_below(self, limit: Self, then: Self, otherwise: Self) -> Self {
            F64x8(select::<false>(self.0, limit.0, then.0, otherwise.0))
        }
        /// One load per row and the transpose [`F64x8::columns`].
        #[inline(always)]
        fn columns8<const N: usize>(rows: [&[f64; 8]; N]) -> [Self; 8] {
            const { assert!(N == 8, "one row per lane") };
            F64x8::columns(std::array::from_fn(|k| rows[k]))
        }
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        /// Values with the cases the sums meet: signs, zero, equal pairs, infinity and NaN.
        const X: [f64; 8] = [1.5, -2.25, 0.0, 3.0, f64::INFINITY, f64::NAN, 1e-300, 7.0];

        fn agrees8(lane: impl Fn(F64x8, F64x8) -> F64x8, alone: impl Fn(f64, f64) -> f64) {
            let same = |got: f64, want: f64| {
                got.to_bits() == want.to_bits() || got.is_nan() && want.is_nan()
            };
            // every pair of values in every lane: x and y rotated by i and j
            for i in 0..8 {
                for j in 0..8 {
                    let x: [f64; 8] = std::array::from_fn(|k| X[(i + k) % 8]);
                    let y: [f64; 8] = std::array::from_fn(|k| X[(j + k) % 8]);
                    let got = lane(F64x8::from_fn(|k| x[k]), F64x8::from_fn(|k| y[k])).lanes();
                    for k in 0..8 {
                        let want = alone(x[k], y[k]);
                        assert!(same(got[k], want), "{}, {}, lane {k}", x[k], y[k]);
                    }
                }
            }
        }

        #[test]
        fn every_lane_operation_on_eight_lanes_is_the_scalar_one_lane_by_lane() {
            every_real_operation!(agrees8);
            agrees8(|x, y| x.select_below(y, x, y), |x, y| x.select_lt(y, x, y));
        }

        #[test]
        fn columns_transpose_eight_rows_as_element_by_element() {
            let rows: [[f64; 8]; 8] =
                std::array::from_fn(|k| std::array::from_fn(|d| (10 * k + d) as f64 - 0.5));
            let want: [[f64; 8]; 8] = std::array::from_fn(|d| std::array::from_fn(|k| rows[k][d]));
            let refs: [&[f64; 8]; 8] = std::array::from_fn(|k| &rows[k]);
            assert_eq!(F64x8::columns(refs).map(|c| c.lanes()), want);
            assert_eq!(<F64x8 as Wide>::columns8(refs).map(|c| c.lanes()), want);
            let by_element: [F64x4; 8] =
                Wide::columns8(std::array::from_fn::<_, 4, _>(|k| refs[k]));
            assert_eq!(
                by_element.map(|c| c.lanes()),
                std::array::from_fn(|d| [0, 1, 2, 3].map(|k| rows[k][d]))
            );
        }

        #[test]
        fn eight_lanes_add_as_a_tree_of_their_halves() {
            let x = [1e16, 1.0, -1e16, 3.0, 0.5, -1e16, 2.0, 1e16];
            let eight = F64x8::from_fn(|k| x[k]);
            assert_eq!(
                eight.halves().map(|h| h.lanes()),
                [[x[0], x[1], x[2], x[3]], [x[4], x[5], x[6], x[7]]]
            );
            assert_eq!(
                Wide::sum(eight),
                ((x[0] + x[1]) + (x[2] + x[3])) + ((x[4] + x[5]) + (x[6] + x[7]))
            );
            assert_eq!((eight.largest(), eight.smallest()), (1e16, -1e16));
        }
    }
}

/// What the pair terms need of a vector whose components are [`Real`]: a spatial [`Vector`]
/// (components f64) or [`Lanes`] (components [`F64x2`], [`F64x4`] or `F64x8`).
pub trait PairVector:
    Copy
    + Debug
    + Default
    + Send
    + Sync
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<<Self as PairVector>::R, Output = Self>
    + AddAssign
    + SubAssign
    + 'static
{
    /// The component type.
    type R: Real;
    /// Number of spatial dimensions.
    const NDIM: usize;
    /// Scalar product a·b.
    fn dot(self, other: Self) -> Self::R;
    /// Component `d` (0-based).
    fn component(self, d: usize) -> Self::R;
    /// The vector with components `c` (those beyond NDIM ignored).
    fn from_components(c: [Self::R; 3]) -> Self;
}

impl<V: Vector> PairVector for V {
    type R = f64;
    const NDIM: usize = V::NDIM;
    #[inline(always)]
    fn dot(self, other: Self) -> f64 {
        Vector::dot(self, other)
    }
    #[inline(always)]
    fn component(self, d: usize) -> f64 {
        self.get(d)
    }
    #[inline(always)]
    fn from_components(c: [f64; 3]) -> Self {
        V::from_slice(&c)
    }
}

/// Spatial vectors side by side: component d of all in one [`Wide`] (two by default).
#[derive(Copy, Clone, Debug, Default)]
pub struct Lanes<V: Vector, R: Wide = F64x2> {
    c: [R; 3],
    _dim: PhantomData<V>,
}

impl<V: Vector> Lanes<V> {
    /// The lanes (a, b).
    #[inline(always)]
    pub fn new(a: V, b: V) -> Self {
        Self::gather([a, b])
    }
}

impl<V: Vector, R: Wide> Lanes<V, R> {
    /// The lanes with components `c` (those beyond NDIM ignored).
    #[inline(always)]
    pub fn from_components(c: [R; 3]) -> Self {
        Self::from_fn(|d| c[d])
    }
    #[inline(always)]
    fn from_fn(f: impl Fn(usize) -> R) -> Self {
        let mut c = [R::default(); 3];
        for (d, cd) in c.iter_mut().enumerate().take(V::NDIM) {
            *cd = f(d);
        }
        Lanes {
            c,
            _dim: PhantomData,
        }
    }
    /// The vectors `v` side by side, one per lane.
    #[inline(always)]
    pub fn gather<const N: usize>(v: [V; N]) -> Self {
        const { assert!(N == R::N, "one vector per lane") };
        Self::from_fn(|d| R::from_fn(|k| v[k].get(d)))
    }
    /// `a` in every lane.
    #[inline(always)]
    pub fn splat(a: V) -> Self {
        Self::from_fn(|d| R::splat(a.get(d)))
    }
    /// The lanes added ([`Wide::sum`]).
    #[inline(always)]
    pub fn sum(self) -> V {
        let mut v = V::ZERO;
        for d in 0..V::NDIM {
            v.set(d, self.c[d].sum());
        }
        v
    }
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(R, R) -> R) -> Self {
        Self::from_fn(|d| f(self.c[d], o.c[d]))
    }
}

impl<V: Vector, R: Wide> Add for Lanes<V, R> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self.zip(o, |x, y| x + y)
    }
}
impl<V: Vector, R: Wide> Sub for Lanes<V, R> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self.zip(o, |x, y| x - y)
    }
}
impl<V: Vector, R: Wide> Neg for Lanes<V, R> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self::from_fn(|d| -self.c[d])
    }
}
impl<V: Vector, R: Wide> Mul<R> for Lanes<V, R> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: R) -> Self {
        Self::from_fn(|d| self.c[d] * s)
    }
}
impl<V: Vector, R: Wide> AddAssign for Lanes<V, R> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
/// Four lanes summed on two ([`F64x2`]'s `AddAssign<F64x4>`), component by component.
impl<V: Vector> AddAssign<Lanes<V, F64x4>> for Lanes<V> {
    #[inline(always)]
    fn add_assign(&mut self, o: Lanes<V, F64x4>) {
        for d in 0..V::NDIM {
            self.c[d] += o.c[d];
        }
    }
}
/// As the sum.
impl<V: Vector> SubAssign<Lanes<V, F64x4>> for Lanes<V> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Lanes<V, F64x4>) {
        for d in 0..V::NDIM {
            self.c[d] -= o.c[d];
        }
    }
}
impl<V: Vector, R: Wide> SubAssign for Lanes<V, R> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl<V: Vector, R: Wide> PairVector for Lanes<V, R> {
    type R = R;
    const NDIM: usize = V::NDIM;
    #[inline(always)]
    fn dot(self, o: Self) -> R {
        let mut s = self.c[0] * o.c[0];
        for d in 1..V::NDIM {
            s += self.c[d] * o.c[d];
        }
        s
    }
    #[inline(always)]
    fn component(self, d: usize) -> R {
        self.c[d]
    }
    #[inline(always)]
    fn from_components(c: [R; 3]) -> Self {
        Lanes::from_components(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values with the cases the sums meet: signs, zero, equal pairs, infinity and NaN.
    const X: [f64; 8] = [1.5, -2.25, 0.0, 3.0, f64::INFINITY, f64::NAN, 1e-300, 7.0];

    /// `lane` on two lanes gives, lane by lane, the bits `alone` gives on each value (any NaN for
    /// a NaN: its sign and payload are not specified).
    fn agrees(lane: impl Fn(F64x2, F64x2) -> F64x2, alone: impl Fn(f64, f64) -> f64) {
        for &x0 in &X {
            for &y0 in &X {
                let (x, y) = (F64x2::new(x0, -y0), F64x2::new(y0, x0));
                let got = lane(x, y).lanes();
                let want = [alone(x0, y0), alone(-y0, x0)];
                for k in 0..2 {
                    let same = got[k].to_bits() == want[k].to_bits();
                    assert!(
                        same || got[k].is_nan() && want[k].is_nan(),
                        "{x0}, {y0}, lane {k}"
                    );
                }
            }
        }
    }

    #[test]
    fn every_lane_operation_is_the_scalar_one_lane_by_lane() {
        every_real_operation!(agrees);
    }

    #[test]
    fn the_portable_lanes_are_the_scalar_operations_too() {
        use super::portable as p;
        let two = |x: F64x2| p::new(x.lanes()[0], x.lanes()[1]);
        let back = |x: p::Pair| F64x2::new(p::lanes(x)[0], p::lanes(x)[1]);
        agrees(|x, y| back(p::add(two(x), two(y))), |x, y| x + y);
        agrees(|x, y| back(p::sub(two(x), two(y))), |x, y| x - y);
        agrees(|x, y| back(p::mul(two(x), two(y))), |x, y| x * y);
        agrees(|x, y| back(p::div(two(x), two(y))), |x, y| x / y);
        agrees(|x, _| back(p::neg(two(x))), |x, _| -x);
        agrees(|x, _| back(p::sqrt(two(x))), |x, _| x.sqrt());
        agrees(|x, _| back(p::abs(two(x))), |x, _| x.abs());
        agrees(|x, y| back(p::larger(two(x), two(y))), |x, y| x.larger(y));
        agrees(|x, y| back(p::smaller(two(x), two(y))), |x, y| x.smaller(y));
        let limit = p::new(1.5, 1.5);
        let le = |x, y| back(p::select(p::le(two(x), limit), two(x), two(y)));
        agrees(le, |x, y| x.select_le(1.5, x, y));
        let lt = |x, y| back(p::select(p::lt(two(x), limit), two(x), two(y)));
        agrees(lt, |x, y| x.select_lt(1.5, x, y));
        for &x0 in &X {
            for &y0 in &X {
                let (x, y) = (F64x2::new(x0, y0), F64x2::new(y0, x0));
                assert_eq!(p::mask_lanes(p::lt(two(x), two(y))), [x0 < y0, y0 < x0]);
            }
        }
    }

    /// `lane` on four lanes gives, lane by lane, the bits `alone` gives on each value, both
    /// for [`F64x4`] and for the four lanes as two [`F64x2`] (the build without AVX).
    fn agrees4(
        lane: impl Fn(F64x4, F64x4) -> F64x4,
        pairs: impl Fn(quad_pairs::Quad, quad_pairs::Quad) -> quad_pairs::Quad,
        alone: impl Fn(f64, f64) -> f64,
    ) {
        let same =
            |got: f64, want: f64| got.to_bits() == want.to_bits() || got.is_nan() && want.is_nan();
        for &x0 in &X {
            for &y0 in &X {
                let x = [x0, -y0, y0 * 0.5, 3.0];
                let y = [y0, x0, -1.0, x0];
                let want: [f64; 4] = std::array::from_fn(|k| alone(x[k], y[k]));
                let got = lane(F64x4::from_fn(|k| x[k]), F64x4::from_fn(|k| y[k])).lanes();
                let got2 = quad_pairs::lanes(pairs(quad_pairs::new(x), quad_pairs::new(y)));
                for k in 0..4 {
                    assert!(same(got[k], want[k]), "{x0}, {y0}, lane {k}");
                    assert!(same(got2[k], want[k]), "{x0}, {y0}, lane {k} (pairs)");
                }
            }
        }
    }

    #[test]
    fn every_lane_operation_on_four_lanes_is_the_scalar_one_lane_by_lane() {
        use quad_pairs as p;
        agrees4(|x, y| x + y, p::add, |x, y| x + y);
        agrees4(|x, y| x - y, p::sub, |x, y| x - y);
        agrees4(|x, y| x * y, p::mul, |x, y| x * y);
        agrees4(|x, y| x / y, p::div, |x, y| x / y);
        agrees4(|x, _| -x, |x, _| p::neg(x), |x, _| -x);
        agrees4(|x, _| x.sqrt(), |x, _| p::sqrt(x), |x, _| x.sqrt());
        agrees4(|x, _| x.abs(), |x, _| p::abs(x), |x, _| x.abs());
        agrees4(|x, y| x.larger(y), p::larger, |x, y| x.larger(y));
        agrees4(|x, y| x.smaller(y), p::smaller, |x, y| x.smaller(y));
        let sel = |x: p::Quad, y| p::select(p::lt(x, p::new([1.5; 4])), x, y);
        agrees4(
            |x, y| x.select_lt(1.5, x, y),
            sel,
            |x, y| x.select_lt(1.5, x, y),
        );
        let sel = |x: p::Quad, y| p::select(p::le(x, p::new([1.5; 4])), x, y);
        agrees4(
            |x, y| x.select_le(1.5, x, y),
            sel,
            |x, y| x.select_le(1.5, x, y),
        );
        let cos = |x: p::Quad, _| x.map(|h| Real::map(h, f64::cos));
        agrees4(|x, _| x.map(f64::cos), cos, |x, _| x.cos());
    }

    #[test]
    fn four_lanes_summed_on_two_add_lanes_0_and_1_then_2_and_3() {
        let (a, b, c, d) = (1e16, 1.0, -1e16, 3.0);
        let four = F64x4::from_fn(|k| [a, b, c, d][k]);
        let mut two = F64x2::new(0.5, 0.25);
        two += four;
        assert_eq!(two.lanes(), [(0.5 + a) + c, (0.25 + b) + d]);
        two -= four;
        assert_eq!(
            two.lanes(),
            [(((0.5 + a) + c) - a) - c, (((0.25 + b) + d) - b) - d]
        );
        assert_eq!(four.halves().map(|h| h.lanes()), [[a, b], [c, d]]);
        let pairs = quad_pairs::halves(quad_pairs::new([a, b, c, d]));
        assert_eq!(pairs.map(|h| h.lanes()), [[a, b], [c, d]]);
        assert_eq!(Wide::sum(four), (a + b) + (c + d));
        assert_eq!((four.largest(), four.smallest()), (a, c));
    }

    #[test]
    fn columns_transpose_four_rows_with_and_without_avx() {
        let rows: [[f64; 4]; 4] =
            std::array::from_fn(|k| std::array::from_fn(|d| (10 * k + d) as f64 - 0.5));
        let want: [[f64; 4]; 4] = std::array::from_fn(|d| std::array::from_fn(|k| rows[k][d]));
        let refs = [0, 1, 2, 3].map(|k| &rows[k]);
        assert_eq!(F64x4::columns(refs).map(|c| c.lanes()), want);
        assert_eq!(quad_pairs::columns(refs).map(quad_pairs::lanes), want);
    }

    #[test]
    fn four_lanes_below_compare_lane_by_lane() {
        use quad_pairs as p;
        for &x0 in &X {
            for &y0 in &X {
                let (x, y) = ([x0, y0, -x0, 1.5], [y0, x0, 1.5, -y0]);
                let want: [bool; 4] = std::array::from_fn(|k| x[k] < y[k]);
                let (x4, y4) = (F64x4::from_fn(|k| x[k]), F64x4::from_fn(|k| y[k]));
                assert_eq!(x4.lanes_below(y4), want, "{x0}, {y0}");
                assert_eq!(
                    p::mask_lanes(p::lt(p::new(x), p::new(y))),
                    want,
                    "{x0}, {y0}"
                );
            }
        }
    }

    #[test]
    fn lanes_below_compares_lane_by_lane() {
        for &x0 in &X {
            for &y0 in &X {
                let (x, y) = (F64x2::new(x0, y0), F64x2::new(y0, x0));
                assert_eq!(x.lanes_below(y), [x0 < y0, y0 < x0], "{x0}, {y0}");
            }
        }
    }

    #[test]
    fn lane_vectors_add_their_lanes_and_dot_per_lane() {
        use glam::DVec2;
        let (a, b) = (DVec2::new(1.0, 2.0), DVec2::new(-3.0, 0.5));
        let v = Lanes::new(a, b);
        assert_eq!(v.sum(), a + b);
        assert_eq!(v.dot(Lanes::splat(b)).lanes(), [a.dot(b), b.dot(b)]);
        assert_eq!((v * F64x2::new(2.0, 3.0)).sum(), a * 2.0 + b * 3.0);
        assert_eq!(F64x2::new(1.0, 3.0).largest(), 3.0);
        assert_eq!(F64x2::new(f64::NAN, 1.0).largest(), 1.0);
        assert_eq!(F64x2::new(4.0, -1.0).smallest(), -1.0);
    }
}
