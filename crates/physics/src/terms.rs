use std::ops::{Add, Mul};

use serde::{Deserialize, Serialize};

/// One value per physics term, in the order of the user's card: γ1 gravity, γ2 restrain,
/// γ3 pin, γ4 bending, γ5 smoothing, γ6 collision. `Terms<f64>` holds weights or term values,
/// `Terms<Tensor<1>>` the differentiable losses.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Terms<T> {
    pub gravity: T,
    pub restrain: T,
    pub pin: T,
    pub bending: T,
    pub smoothing: T,
    pub collision: T,
}

impl<T> Terms<T> {
    /// The terms' names, in field order.
    pub const NAMES: [&'static str; 6] = ["gravity", "restrain", "pin", "bending", "smoothing", "collision"];

    /// A value per term from its name, called in field order.
    pub fn from_fn(mut f: impl FnMut(&'static str) -> T) -> Self {
        let [g, r, p, b, s, c] = Self::NAMES;
        Self { gravity: f(g), restrain: f(r), pin: f(p), bending: f(b), smoothing: f(s), collision: f(c) }
    }

    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> Terms<U> {
        Terms {
            gravity: f(self.gravity),
            restrain: f(self.restrain),
            pin: f(self.pin),
            bending: f(self.bending),
            smoothing: f(self.smoothing),
            collision: f(self.collision),
        }
    }

    pub fn as_ref(&self) -> Terms<&T> {
        Terms {
            gravity: &self.gravity,
            restrain: &self.restrain,
            pin: &self.pin,
            bending: &self.bending,
            smoothing: &self.smoothing,
            collision: &self.collision,
        }
    }

    pub fn zip<U>(self, other: Terms<U>) -> Terms<(T, U)> {
        Terms {
            gravity: (self.gravity, other.gravity),
            restrain: (self.restrain, other.restrain),
            pin: (self.pin, other.pin),
            bending: (self.bending, other.bending),
            smoothing: (self.smoothing, other.smoothing),
            collision: (self.collision, other.collision),
        }
    }

    /// (name, value) pairs in field order.
    pub fn named(&self) -> [(&'static str, &T); 6] {
        let [g, r, p, b, s, c] = Self::NAMES;
        [
            (g, &self.gravity),
            (r, &self.restrain),
            (p, &self.pin),
            (b, &self.bending),
            (s, &self.smoothing),
            (c, &self.collision),
        ]
    }

    /// The value of the term named `name`.
    pub fn get_mut(&mut self, name: &str) -> Option<&mut T> {
        match name {
            "gravity" => Some(&mut self.gravity),
            "restrain" => Some(&mut self.restrain),
            "pin" => Some(&mut self.pin),
            "bending" => Some(&mut self.bending),
            "smoothing" => Some(&mut self.smoothing),
            "collision" => Some(&mut self.collision),
            _ => None,
        }
    }
}

impl<T: Clone + Mul<f64, Output = T> + Add<Output = T>> Terms<T> {
    /// `Σ γ_k L_k`, summed in field order (the same bits for f64 values however they were
    /// computed).
    pub fn weighted_sum(&self, gamma: &Terms<f64>) -> T {
        self.gravity.clone() * gamma.gravity
            + self.restrain.clone() * gamma.restrain
            + self.pin.clone() * gamma.pin
            + self.bending.clone() * gamma.bending
            + self.smoothing.clone() * gamma.smoothing
            + self.collision.clone() * gamma.collision
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_fields_and_the_sum_weighs_each_term() {
        let t = Terms::<f64>::from_fn(|n| Terms::<f64>::NAMES.iter().position(|m| *m == n).map_or(0.0, |i| i as f64));
        assert_eq!(t.named().map(|(_, v)| *v), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        let gamma = Terms { gravity: 1.0, restrain: 10.0, pin: 100.0, bending: 1e3, smoothing: 1e4, collision: 1e5 };
        assert_eq!(t.weighted_sum(&gamma), 10.0 + 200.0 + 3e3 + 4e4 + 5e5);
        let mut u = t;
        *u.get_mut("pin").expect("a term") = 7.0;
        assert_eq!(u.pin, 7.0);
        assert!(u.get_mut("wind").is_none());
        assert_eq!(t.zip(u).map(|(a, b)| b - a).pin, 5.0);
    }
}
