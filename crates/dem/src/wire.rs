//! The bytes of an exchange between ranks (`crate::dist`): values written little-endian
//! in order and read back in the same order, every f64 bit for bit.

use glam::{DMat3, DVec3};

use crate::stress::PairSums;

/// Bytes written for an exchange: little-endian, every f64 bit for bit.
#[derive(Debug, Default)]
pub(crate) struct Wire(pub(crate) Vec<u8>);

impl Wire {
    pub(crate) fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub(crate) fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub(crate) fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub(crate) fn vec3(&mut self, v: DVec3) {
        for x in v.to_array() {
            self.f64(x);
        }
    }
    pub(crate) fn sums(&mut self, s: &PairSums) {
        for x in s.tensor.to_cols_array() {
            self.f64(x);
        }
        self.vec3(s.stiffness);
        self.u64(s.count);
    }
    pub(crate) fn list(&mut self, v: &[u32]) {
        self.u32(v.len() as u32);
        for &x in v {
            self.u32(x);
        }
    }
}

/// Reads what a [`Wire`] wrote, in the same order.
pub(crate) struct Reader<'a>(pub(crate) &'a [u8]);

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let (head, rest) = self.0.split_at(N);
        self.0 = rest;
        head.try_into().expect("split_at gave N bytes")
    }
    pub(crate) fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.take())
    }
    pub(crate) fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    pub(crate) fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take())
    }
    pub(crate) fn vec3(&mut self) -> DVec3 {
        DVec3::new(self.f64(), self.f64(), self.f64())
    }
    pub(crate) fn sums(&mut self) -> PairSums {
        let mut m = [0.0; 9];
        for x in &mut m {
            *x = self.f64();
        }
        PairSums {
            tensor: DMat3::from_cols_array(&m),
            stiffness: self.vec3(),
            count: self.u64(),
        }
    }
    pub(crate) fn list(&mut self) -> Vec<u32> {
        let n = self.u32() as usize;
        (0..n).map(|_| self.u32()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wire_gives_back_every_bit() {
        let mut w = Wire::default();
        let sums = PairSums {
            tensor: DMat3::from_cols_array(&[
                0.1,
                -2.5e-300,
                f64::MIN_POSITIVE,
                3.0,
                4.0,
                5.0,
                6.0,
                7.0,
                -0.0,
            ]),
            stiffness: DVec3::new(1e10, 2.0, f64::NAN),
            count: u64::MAX,
        };
        w.sums(&sums);
        w.list(&[3, 1, 4]);
        let mut r = Reader(&w.0);
        let back = r.sums();
        let bits = |s: &PairSums| {
            let mut v: Vec<u64> = s
                .tensor
                .to_cols_array()
                .iter()
                .map(|x| x.to_bits())
                .collect();
            v.extend(s.stiffness.to_array().map(f64::to_bits));
            v.push(s.count);
            v
        };
        assert_eq!(bits(&back), bits(&sums));
        assert_eq!(r.list(), vec![3, 1, 4]);
        assert!(r.0.is_empty());
    }
}
