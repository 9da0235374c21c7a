//! End positions of [`LANES`] poses at once: the expanded DH product of
//! [`Chain::end_position_unchecked`] (report eq. 2.1–2.4, `T = Π T(i−1,i)(qi + offset_i)`),
//! with every scalar replaced by an array of [`LANES`] values, so that one arithmetic
//! statement covers eight poses and the compiler emits one SIMD instruction for it.
//!
//! Runtime dispatch without `unsafe` in our code: [`pulp::Arch::dispatch`] calls
//! [`WithSimd::with_simd`] inside a function compiled for the best instruction set the CPU
//! has (AVX2 or better on x86-64, NEON on aarch64, SSE2 otherwise); everything below is
//! `#[inline(always)]`, so it is compiled into that function and auto-vectorised there.
//!
//! Bit-identical to the scalar path: the lanes evaluate the very same operations in the same
//! order (Rust never contracts `a * b + c` into a fused multiply–add, and lane-wise IEEE
//! arithmetic rounds exactly as scalar arithmetic), and the sine/cosine is
//! [`crate::trig::sin_cos_reduced`], written with selects instead of branches. The
//! workspace test `lanes_equal_scalar_fk` checks equality bit for bit.

use pulp::{Simd, WithSimd};

use crate::chain::{Chain, Twist};
use crate::dh::Convention;
use crate::trig::sin_cos_reduced;

/// Poses per call (8 doubles = one AVX-512 register, two AVX2 registers).
pub const LANES: usize = 8;

/// One value per lane.
pub type V = [f64; LANES];

#[inline(always)]
fn splat(v: f64) -> V {
    [v; LANES]
}

/// a·x + b·y, lane by lane, for a 3-vector of lanes (`lin` of the scalar product).
#[inline(always)]
fn lin(a: &V, x: &[V; 3], b: &V, y: &[V; 3]) -> [V; 3] {
    let mut o = [splat(0.0); 3];
    for k in 0..3 {
        for l in 0..LANES {
            o[k][l] = a[l] * x[k][l] + b[l] * y[k][l];
        }
    }
    o
}

#[inline(always)]
fn neg(x: &[V; 3]) -> [V; 3] {
    let mut o = *x;
    for v in o.iter_mut().flatten() {
        *v = -*v;
    }
    o
}

/// Lane version of `Twist::mix`: (cos α·x + sin α·y, −sin α·x + cos α·y).
#[inline(always)]
fn mix(t: Twist, ca: f64, sa: f64, x: &[V; 3], y: &[V; 3]) -> ([V; 3], [V; 3]) {
    match t {
        Twist::Zero => (*x, *y),
        Twist::PlusHalfPi => (*y, neg(x)),
        Twist::MinusHalfPi => (neg(y), *x),
        Twist::General => (
            lin(&splat(ca), x, &splat(sa), y),
            lin(&splat(-sa), x, &splat(ca), y),
        ),
    }
}

/// p += s·v, lane by lane.
#[inline(always)]
fn add_scaled(p: &mut [V; 3], s: f64, v: &[V; 3]) {
    for k in 0..3 {
        for l in 0..LANES {
            p[k][l] += s * v[k][l];
        }
    }
}

/// End positions of the poses `q[i][l]` (joint i, lane l), without checks: `q.len()` is the
/// chain's dof and every θ = q + offset must satisfy [`crate::trig::in_fast_range`].
#[inline(always)]
pub fn end_positions(chain: &Chain, q: &[V]) -> [V; 3] {
    let one = splat(1.0);
    let zero = splat(0.0);
    let mut r = [[one, zero, zero], [zero, one, zero], [zero, zero, one]];
    let mut p = [zero; 3];
    for (qi, j) in q.iter().zip(&chain.joints) {
        let mut st = zero;
        let mut ct = zero;
        for l in 0..LANES {
            (st[l], ct[l]) = sin_cos_reduced(qi[l] + j.offset);
        }
        let mut nst = zero;
        for l in 0..LANES {
            nst[l] = -st[l];
        }
        match chain.convention {
            Convention::Modified => {
                if j.a != 0.0 {
                    add_scaled(&mut p, j.a, &r[0]);
                }
                let (c1, c2) = mix(j.twist, j.ca, j.sa, &r[1], &r[2]);
                if j.d != 0.0 {
                    add_scaled(&mut p, j.d, &c2);
                }
                let c0 = lin(&ct, &r[0], &st, &c1);
                let c1 = lin(&nst, &r[0], &ct, &c1);
                r = [c0, c1, c2];
            }
            Convention::Standard => {
                if j.d != 0.0 {
                    add_scaled(&mut p, j.d, &r[2]);
                }
                let c0 = lin(&ct, &r[0], &st, &r[1]);
                let c1 = lin(&nst, &r[0], &ct, &r[1]);
                if j.a != 0.0 {
                    add_scaled(&mut p, j.a, &c0);
                }
                let (n1, n2) = mix(j.twist, j.ca, j.sa, &c1, &r[2]);
                r = [c0, n1, n2];
            }
        }
    }
    p
}

/// A batch of blocks of poses evaluated under one SIMD dispatch: `q[b]` holds block b
/// (joint-major lanes), `out[b]` receives its positions.
pub struct Batch<'a> {
    /// The chain.
    pub chain: &'a Chain,
    /// Joint values per block, `[joint][lane]` (only the first `dof` rows are read).
    pub q: &'a [[V; 16]],
    /// Positions per block, `[axis][lane]`.
    pub out: &'a mut [[V; 3]],
}

impl WithSimd for Batch<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) -> Self::Output {
        let n = self.chain.dof();
        for (q, o) in self.q.iter().zip(self.out.iter_mut()) {
            *o = end_positions(self.chain, &q[..n]);
        }
    }
}

/// Evaluates every block of `q` into `out` with the best SIMD the CPU offers.
pub fn end_positions_batch(chain: &Chain, q: &[[V; 16]], out: &mut [[V; 3]]) {
    pulp::Arch::new().dispatch(Batch { chain, q, out });
}
