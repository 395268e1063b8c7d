//! Dormand–Prince 5(4) embedded Runge–Kutta pair with adaptive step control.
//!
//! Autonomous systems of fixed size `N` on the stack (no allocation). The caller drives
//! the steps (see [`Dp54::step`]) so that it can locate events itself; the profile
//! integrator uses this to end exactly on the large sphere's contact line.

/// Butcher tableau of Dormand & Prince (1980), the RK5(4)7M pair.
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: 5th-order minus embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Result of one attempted step.
#[derive(Debug, Clone, Copy)]
pub struct Step<const N: usize> {
    /// State after the step (5th-order solution).
    pub y: [f64; N],
    /// Derivative at the new state (first stage of the next step, FSAL).
    pub dy: [f64; N],
    /// Scaled RMS error estimate; the step is acceptable when `err <= 1`.
    pub err: f64,
}

/// Adaptive Dormand–Prince 5(4) integrator for `y' = f(y)`.
#[derive(Debug, Clone, Copy)]
pub struct Dp54<const N: usize> {
    /// Relative tolerance per component.
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: [f64; N],
}

impl<const N: usize> Dp54<N> {
    /// One trial step of size `h` from `y` with derivative `dy = f(y)`.
    #[inline]
    pub fn step<F: Fn(&[f64; N]) -> [f64; N]>(
        &self,
        f: &F,
        y: &[f64; N],
        dy: &[f64; N],
        h: f64,
    ) -> Step<N> {
        let k1 = dy;
        let mut t = [0.0; N];
        for i in 0..N {
            t[i] = y[i] + h * A21 * k1[i];
        }
        let k2 = f(&t);
        for i in 0..N {
            t[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        let k3 = f(&t);
        for i in 0..N {
            t[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        let k4 = f(&t);
        for i in 0..N {
            t[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        let k5 = f(&t);
        for i in 0..N {
            t[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        let k6 = f(&t);
        let mut y_new = [0.0; N];
        for i in 0..N {
            y_new[i] = y[i] + h * (B1 * k1[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i]);
        }
        let k7 = f(&y_new);
        let mut sum = 0.0;
        for i in 0..N {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let sc = self.atol[i] + self.rtol * y[i].abs().max(y_new[i].abs());
            let q = e / sc;
            sum += q * q;
        }
        Step {
            y: y_new,
            dy: k7,
            err: (sum / N as f64).sqrt(),
        }
    }

    /// Step-size factor after a step with scaled error `err` (safety 0.9, limits 0.2–5).
    #[inline]
    pub fn factor(err: f64) -> f64 {
        if err <= 1e-12 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        }
    }
}
