//! The two sides of the robot and of the human body, and a value per side: the crate's one
//! convention for every pair it stores (hand links, arm joints, hand poses), right then left.

use std::ops::{Index, IndexMut};

use serde::{Deserialize, Serialize};

/// A side of the robot or of the body. In a frame with x forward and z up the right side
/// lies at negative y, the left at positive y.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// The right side.
    Right,
    /// The left side.
    Left,
}

impl Side {
    /// Both sides, right then left.
    pub const BOTH: [Side; 2] = [Side::Right, Side::Left];

    /// The side's name in files and messages (`right`, `left`).
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Right => "right",
            Side::Left => "left",
        }
    }

    /// `+1` for the right side, `-1` for the left: the side lies at `-sign` along y.
    pub fn sign(self) -> f64 {
        match self {
            Side::Right => 1.0,
            Side::Left => -1.0,
        }
    }
}

/// One value per side (`right`, `left` in files); `sides[Side::Right]` reads one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[serde(bound(deserialize = "T: Deserialize<'de> + Default"))]
pub struct Sides<T> {
    /// The right side's value.
    pub right: T,
    /// The left side's value.
    pub left: T,
}

impl<T> Sides<T> {
    /// The pair of `right` and `left`.
    pub fn new(right: T, left: T) -> Sides<T> {
        Sides { right, left }
    }

    /// The pair of `value(Side::Right)` and `value(Side::Left)`, computed right first.
    pub fn from_fn(mut value: impl FnMut(Side) -> T) -> Sides<T> {
        let right = value(Side::Right);
        Sides {
            right,
            left: value(Side::Left),
        }
    }

    /// The pair of references.
    pub fn as_ref(&self) -> Sides<&T> {
        Sides::new(&self.right, &self.left)
    }

    /// Each side's value through `f`, right first.
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> Sides<U> {
        let right = f(self.right);
        Sides {
            right,
            left: f(self.left),
        }
    }

    /// The sides with their values, right then left.
    pub fn iter(&self) -> impl Iterator<Item = (Side, &T)> {
        [(Side::Right, &self.right), (Side::Left, &self.left)].into_iter()
    }
}

impl<T> Index<Side> for Sides<T> {
    type Output = T;

    fn index(&self, side: Side) -> &T {
        match side {
            Side::Right => &self.right,
            Side::Left => &self.left,
        }
    }
}

impl<T> IndexMut<Side> for Sides<T> {
    fn index_mut(&mut self, side: Side) -> &mut T {
        match side {
            Side::Right => &mut self.right,
            Side::Left => &mut self.left,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sides_index_map_and_iterate_right_then_left() {
        let mut s = Sides::new(1, 2);
        assert_eq!((s[Side::Right], s[Side::Left]), (1, 2));
        s[Side::Left] = 5;
        assert_eq!(s.map(|x| 10 * x), Sides::new(10, 50));
        let order: Vec<(Side, i32)> = s.iter().map(|(side, &x)| (side, x)).collect();
        assert_eq!(order, [(Side::Right, 1), (Side::Left, 5)]);
        let mut calls = Vec::new();
        let built = Sides::from_fn(|side| {
            calls.push(side);
            side.as_str()
        });
        assert_eq!(built, Sides::new("right", "left"));
        assert_eq!(calls, Side::BOTH);
    }

    #[test]
    fn sides_read_from_yaml_with_a_side_absent_and_refuse_other_keys() {
        let s: Sides<Option<String>> = serde_saphyr::from_str("right: hand\n").unwrap();
        assert_eq!(s, Sides::new(Some("hand".to_string()), None));
        let e = serde_saphyr::from_str::<Sides<Option<String>>>("middle: hand\n").unwrap_err();
        assert!(
            e.to_string().starts_with(
                "error: line 1 column 1: unknown field `middle`, expected `right` or `left`"
            ),
            "{e}"
        );
    }
}
