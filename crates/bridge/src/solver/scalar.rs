//! Scalar root finding and maximisation on a bracket (Brent's methods).
//!
//! The bridge has one free parameter once (r, θ, u*) are fixed, the filling angle δ1;
//! the gap condition D*(δ1) = D* and the rupture fold max D*(δ1) are solved with these.

/// Root of `f` in `[a, b]` where `f(a)` and `f(b)` have opposite signs (Brent 1973).
///
/// `fa`, `fb` are the known end values. Stops when the bracket is below `xtol`.
/// Returns `Err` from `f` unchanged, so that a failed evaluation aborts the search.
pub fn brent_root<E, F: FnMut(f64) -> Result<f64, E>>(
    mut f: F,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    xtol: f64,
    max_iter: usize,
) -> Result<f64, E> {
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..max_iter {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
    }
    Ok(b)
}

/// Maximum of a unimodal `f` on `[a, c]` with an interior point `b` where
/// `f(b) >= f(a), f(c)` (Brent's parabolic interpolation with golden-section fallback).
///
/// Returns `(x_max, f(x_max))`.
pub fn brent_max<E, F: FnMut(f64) -> Result<f64, E>>(
    mut f: F,
    a: f64,
    b: f64,
    c: f64,
    fb: f64,
    xtol: f64,
    max_iter: usize,
) -> Result<(f64, f64), E> {
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    let (mut lo, mut hi) = if a < c { (a, c) } else { (c, a) };
    let (mut x, mut w, mut v) = (b, b, b);
    // Work on g = -f (minimisation).
    let (mut gx, mut gw, mut gv) = (-fb, -fb, -fb);
    let mut d: f64 = 0.0;
    let mut e: f64 = 0.0;
    for _ in 0..max_iter {
        let xm = 0.5 * (lo + hi);
        let tol1 = xtol + 1e-12 * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (hi - lo) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (gx - gv);
            let mut q = (x - v) * (gx - gw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let etemp = e;
            if p.abs() < (0.5 * q * etemp).abs() && p > q * (lo - x) && p < q * (hi - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - lo < tol2 || hi - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { lo - x } else { hi - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let gu = -f(u)?;
        if gu <= gx {
            if u >= x {
                lo = x;
            } else {
                hi = x;
            }
            v = w;
            gv = gw;
            w = x;
            gw = gx;
            x = u;
            gx = gu;
        } else {
            if u < x {
                lo = u;
            } else {
                hi = u;
            }
            if gu <= gw || w == x {
                v = w;
                gv = gw;
                w = u;
                gw = gu;
            } else if gu <= gv || v == x || v == w {
                v = u;
                gv = gu;
            }
        }
    }
    Ok((x, -gx))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn root_of_cubic() {
        let f = |x: f64| Ok::<f64, ()>(x * x * x - 2.0 * x - 5.0);
        let x = brent_root(f, 2.0, 3.0, f(2.0).unwrap(), f(3.0).unwrap(), 1e-14, 100).unwrap();
        assert!((x - 2.094_551_481_542_326_5).abs() < 1e-12);
    }

    #[test]
    fn max_of_sine() {
        let f = |x: f64| Ok::<f64, ()>(x.sin());
        let (x, fx) = brent_max(f, 0.0, 1.0, 3.0, 1f64.sin(), 1e-10, 200).unwrap();
        assert!((x - std::f64::consts::FRAC_PI_2).abs() < 1e-8);
        assert!((fx - 1.0).abs() < 1e-15);
    }
}
