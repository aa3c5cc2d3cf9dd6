//! Lanes for kernels written once for one item (`f64`) and for four at a time ([`F4`]).
//!
//! A kernel generic over [`Lane`] does the same IEEE operations in the same order on every
//! lane, and Rust never fuses a multiply and an add on its own, so the four-lane build gives
//! the scalar build's results bit for bit. [`F4`] computes with SSE2 instructions, which
//! every x86-64 has (two 2-lane registers), so the binary needs no CPU check. Four lanes in
//! one AVX register (with a run-time CPU check) measured no faster on net100: moving the
//! bonds' data into lanes and back, not the arithmetic, is what is left.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A number the kernels compute with: `f64`, or four of them.
pub trait Lane: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> {
    /// The value on every lane.
    fn splat(x: f64) -> Self;
    /// Square root, lane by lane (correctly rounded, as `f64::sqrt`).
    fn sqrt(self) -> Self;
    /// Lane by lane: `a` where x, y and z are all zero (`== 0.0`), else `b`.
    fn if_zero3(x: Self, y: Self, z: Self, a: Self, b: Self) -> Self;
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn if_zero3(x: Self, y: Self, z: Self, a: Self, b: Self) -> Self {
        if x == 0.0 && y == 0.0 && z == 0.0 { a } else { b }
    }
}

/// Four f64 lanes: on x86-64 two SSE2 registers (every x86-64 has them), elsewhere a plain
/// array.
#[derive(Clone, Copy, Debug)]
pub struct F4(Repr);

#[cfg(target_arch = "x86_64")]
type Repr = [std::arch::x86_64::__m128d; 2];
#[cfg(not(target_arch = "x86_64"))]
type Repr = [f64; 4];

#[cfg(target_arch = "x86_64")]
mod repr {
    //! SSE2 is part of x86-64: every x86-64 CPU runs these intrinsics (the `unsafe` blocks
    //! around them below rely on that alone).
    pub use std::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_and_pd, _mm_andnot_pd, _mm_cmpeq_pd, _mm_div_pd, _mm_mul_pd, _mm_or_pd, _mm_set_pd, _mm_setzero_pd, _mm_sqrt_pd,
        _mm_sub_pd, _mm_xor_pd,
    };
    #[inline(always)]
    pub fn low_high(v: __m128d) -> [f64; 2] {
        // SAFETY: __m128d is two f64, low lane first.
        unsafe { std::mem::transmute::<__m128d, [f64; 2]>(v) }
    }
}

impl F4 {
    /// Lane l holds `a[l]`.
    #[inline(always)]
    pub fn new(a: [f64; 4]) -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: SSE2 (see `repr`).
            unsafe { F4([repr::_mm_set_pd(a[1], a[0]), repr::_mm_set_pd(a[3], a[2])]) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            F4(a)
        }
    }
    /// The four lanes.
    #[inline(always)]
    pub fn lanes(self) -> [f64; 4] {
        #[cfg(target_arch = "x86_64")]
        {
            let ([a, b], [c, d]) = (repr::low_high(self.0[0]), repr::low_high(self.0[1]));
            [a, b, c, d]
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            self.0
        }
    }
}

impl PartialEq for F4 {
    fn eq(&self, other: &Self) -> bool {
        self.lanes() == other.lanes()
    }
}

macro_rules! lanewise {
    ($trait:ident, $method:ident, $op:tt, $sse:ident) => {
        impl $trait for F4 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, rhs: F4) -> F4 {
                #[cfg(target_arch = "x86_64")]
                {
                    // SAFETY: SSE2 (see `repr`).
                    unsafe { F4([repr::$sse(self.0[0], rhs.0[0]), repr::$sse(self.0[1], rhs.0[1])]) }
                }
                #[cfg(not(target_arch = "x86_64"))]
                {
                    let (a, b) = (self.0, rhs.0);
                    F4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
                }
            }
        }
    };
}
lanewise!(Add, add, +, _mm_add_pd);
lanewise!(Sub, sub, -, _mm_sub_pd);
lanewise!(Mul, mul, *, _mm_mul_pd);
lanewise!(Div, div, /, _mm_div_pd);

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        // Negation flips the sign bit, as f64's does (also of 0 and NaN).
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: SSE2 (see `repr`).
            unsafe {
                let sign = repr::_mm_set_pd(-0.0, -0.0);
                F4([repr::_mm_xor_pd(self.0[0], sign), repr::_mm_xor_pd(self.0[1], sign)])
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let a = self.0;
            F4([-a[0], -a[1], -a[2], -a[3]])
        }
    }
}

impl Lane for F4 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F4::new([x; 4])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: SSE2 (see `repr`).
            unsafe { F4([repr::_mm_sqrt_pd(self.0[0]), repr::_mm_sqrt_pd(self.0[1])]) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let a = self.0;
            F4([a[0].sqrt(), a[1].sqrt(), a[2].sqrt(), a[3].sqrt()])
        }
    }
    #[inline(always)]
    fn if_zero3(x: Self, y: Self, z: Self, a: Self, b: Self) -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            use repr::*;
            macro_rules! pick {
                ($h:expr) => {{
                    let zero = _mm_setzero_pd();
                    let all = _mm_and_pd(_mm_and_pd(_mm_cmpeq_pd(x.0[$h], zero), _mm_cmpeq_pd(y.0[$h], zero)), _mm_cmpeq_pd(z.0[$h], zero));
                    _mm_or_pd(_mm_and_pd(all, a.0[$h]), _mm_andnot_pd(all, b.0[$h]))
                }};
            }
            // SAFETY: SSE2 (see `repr`).
            unsafe { F4([pick!(0), pick!(1)]) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let (x, y, z, a, b) = (x.0, y.0, z.0, a.0, b.0);
            F4([
                f64::if_zero3(x[0], y[0], z[0], a[0], b[0]),
                f64::if_zero3(x[1], y[1], z[1], a[1], b[1]),
                f64::if_zero3(x[2], y[2], z[2], a[2], b[2]),
                f64::if_zero3(x[3], y[3], z[3], a[3], b[3]),
            ])
        }
    }
}

/// A 3-vector of lanes, with glam's formulas for `dot` and `cross` (so that `V3<f64>` gives
/// `DVec3`'s results bit for bit).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V3<T> {
    /// x
    pub x: T,
    /// y
    pub y: T,
    /// z
    pub z: T,
}

impl<T: Lane> V3<T> {
    /// (x·x') + (y·y') + (z·z'), in that order.
    #[inline(always)]
    pub fn dot(self, o: Self) -> T {
        (self.x * o.x) + (self.y * o.y) + (self.z * o.z)
    }
    /// The cross product, as `DVec3::cross`.
    #[inline(always)]
    pub fn cross(self, o: Self) -> Self {
        V3 { x: self.y * o.z - o.y * self.z, y: self.z * o.x - o.z * self.x, z: self.x * o.y - o.x * self.y }
    }
    /// Each component times `s` (`DVec3 * f64`).
    #[inline(always)]
    pub fn scale(self, s: T) -> Self {
        V3 { x: self.x * s, y: self.y * s, z: self.z * s }
    }
    /// `self` where it is not the zero vector, else `other`.
    #[inline(always)]
    pub fn unless_zero(self, other: Self) -> Self {
        V3 { x: T::if_zero3(self.x, self.y, self.z, other.x, self.x), y: T::if_zero3(self.x, self.y, self.z, other.y, self.y), z: T::if_zero3(self.x, self.y, self.z, other.z, self.z) }
    }
}

impl<T: Lane> Add for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        V3 { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl<T: Lane> Sub for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        V3 { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl<T: Lane> Neg for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        V3 { x: -self.x, y: -self.y, z: -self.z }
    }
}

impl From<glam::DVec3> for V3<f64> {
    #[inline(always)]
    fn from(v: glam::DVec3) -> Self {
        V3 { x: v.x, y: v.y, z: v.z }
    }
}

impl From<V3<f64>> for glam::DVec3 {
    #[inline(always)]
    fn from(v: V3<f64>) -> Self {
        glam::DVec3::new(v.x, v.y, v.z)
    }
}

impl V3<F4> {
    /// Four vectors, one per lane.
    #[inline(always)]
    pub fn gather(v: [glam::DVec3; 4]) -> Self {
        V3 { x: F4::new([v[0].x, v[1].x, v[2].x, v[3].x]), y: F4::new([v[0].y, v[1].y, v[2].y, v[3].y]), z: F4::new([v[0].z, v[1].z, v[2].z, v[3].z]) }
    }
    /// The vector of lane `l`.
    #[inline(always)]
    pub fn lanes(&self) -> [glam::DVec3; 4] {
        let (x, y, z) = (self.x.lanes(), self.y.lanes(), self.z.lanes());
        [glam::DVec3::new(x[0], y[0], z[0]), glam::DVec3::new(x[1], y[1], z[1]), glam::DVec3::new(x[2], y[2], z[2]), glam::DVec3::new(x[3], y[3], z[3])]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn lanes_give_glam_s_results_bit_for_bit() {
        let a = [DVec3::new(0.1, -2.3, 4.7), DVec3::new(1e-9, 3.0, -0.0), DVec3::ZERO, DVec3::new(7.0, 1e300, -1e-300)];
        let b = [DVec3::new(-0.3, 0.9, 1.1), DVec3::new(2.0, -1e-7, 5.0), DVec3::new(1.0, 2.0, 3.0), DVec3::new(0.5, 1e-10, 2.0)];
        let (va, vb) = (V3::<F4>::gather(a), V3::<F4>::gather(b));
        for l in 0..4 {
            let bits = |v: DVec3| v.to_array().map(f64::to_bits);
            assert_eq!(bits(va.cross(vb).lanes()[l]), bits(a[l].cross(b[l])));
            assert_eq!(va.dot(vb).lanes()[l].to_bits(), a[l].dot(b[l]).to_bits());
            assert_eq!(va.dot(va).sqrt().lanes()[l].to_bits(), a[l].length().to_bits());
            assert_eq!(bits(va.scale(vb.x).lanes()[l]), bits(a[l] * b[l].x));
            assert_eq!(bits((-va).lanes()[l]), bits(-a[l]));
            assert_eq!(bits((va - vb).lanes()[l]), bits(a[l] - b[l]));
            assert_eq!((va.x / vb.y).lanes()[l].to_bits(), (a[l].x / b[l].y).to_bits());
            let picked = va.unless_zero(vb).lanes()[l];
            assert_eq!(bits(picked), bits(if a[l] == DVec3::ZERO { b[l] } else { a[l] }));
        }
    }
}
