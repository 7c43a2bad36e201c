//! The contact plant's floor profile: a height field h(x) (m, floor frame), piecewise linear
//! through at most [`MAX_FLOOR_POINTS`] vertices and level beyond them; flat at 0 by default.
//!
//! The contact law ([`crate::ContactModel`]) pushes along +y and rubs along x with the point's
//! depth below h(x): the floor's tilt is neglected, which is exact on its level pieces (where
//! a foot stands on a step) and an approximation on the ramps between them.

/// The most vertices a floor profile has.
pub const MAX_FLOOR_POINTS: usize = 32;

/// The steepest ramp a floor profile has, |Δh / Δx|: where the contact's normal, taken along
/// +y, is within 45° of the floor's.
pub const MAX_FLOOR_SLOPE: f64 = 1.0;

/// A floor profile: vertices (x, h) in increasing x (m), linear between them, h of the first
/// before it and of the last after it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floor {
    points: [[f64; 2]; MAX_FLOOR_POINTS],
    len: usize,
}

/// The level floor at h = 0.
pub(crate) static LEVEL: Floor = Floor {
    points: [[0.0; 2]; MAX_FLOOR_POINTS],
    len: 0,
};

impl Default for Floor {
    /// The level floor at h = 0.
    fn default() -> Self {
        LEVEL
    }
}

/// Why a list of vertices is not a floor profile.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FloorError {
    /// More vertices than [`MAX_FLOOR_POINTS`].
    #[error("{count} vertices, more than {MAX_FLOOR_POINTS}")]
    TooMany {
        /// The number given.
        count: usize,
    },
    /// A coordinate that is not finite, or a height beyond ±1 m.
    #[error("vertex {index} ({x}, {h}) is not finite or its height is beyond ±1 m")]
    Vertex {
        /// The vertex's index.
        index: usize,
        /// Its x, m.
        x: f64,
        /// Its height, m.
        h: f64,
    },
    /// Vertices not in increasing x.
    #[error("vertex {index}'s x = {x} m is not beyond the one before it")]
    Order {
        /// The vertex's index.
        index: usize,
        /// Its x, m.
        x: f64,
    },
    /// A ramp steeper than [`MAX_FLOOR_SLOPE`].
    #[error("the ramp up to vertex {index} has slope {slope}, steeper than {MAX_FLOOR_SLOPE}")]
    Slope {
        /// The ramp's upper vertex index.
        index: usize,
        /// Its slope Δh / Δx.
        slope: f64,
    },
}

impl Floor {
    /// The profile through `vertices` ((x, h), m).
    pub fn new(vertices: &[[f64; 2]]) -> Result<Floor, FloorError> {
        if vertices.len() > MAX_FLOOR_POINTS {
            return Err(FloorError::TooMany {
                count: vertices.len(),
            });
        }
        let mut floor = Floor::default();
        for (index, &[x, h]) in vertices.iter().enumerate() {
            if !(x.is_finite() && h.abs() <= 1.0) {
                return Err(FloorError::Vertex { index, x, h });
            }
            if let Some(&[x0, h0]) = index.checked_sub(1).map(|i| &vertices[i]) {
                if !(x > x0) {
                    return Err(FloorError::Order { index, x });
                }
                let slope = (h - h0) / (x - x0);
                if !(slope.abs() <= MAX_FLOOR_SLOPE) {
                    return Err(FloorError::Slope { index, slope });
                }
            }
            floor.points[index] = [x, h];
        }
        floor.len = vertices.len();
        Ok(floor)
    }

    /// The vertices, (x, h), m.
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.points[..self.len]
    }

    /// The profile over [`lo`, `hi`] (m) as a polyline: its ends and the vertices between them.
    pub fn outline(&self, lo: f64, hi: f64) -> Vec<[f64; 2]> {
        let inside = self.vertices().iter().filter(|p| p[0] > lo && p[0] < hi);
        let mut line = vec![[lo, self.height(lo)]];
        line.extend(inside.copied());
        line.push([hi, self.height(hi)]);
        line
    }

    /// h(x), m (floor frame).
    #[inline]
    pub fn height(&self, x: f64) -> f64 {
        let p = self.vertices();
        let Some(first) = p.first() else {
            return 0.0;
        };
        if !(x > first[0]) {
            return first[1];
        }
        for pair in p.windows(2) {
            let ([x0, h0], [x1, h1]) = (pair[0], pair[1]);
            if x <= x1 {
                return h0 + (h1 - h0) * ((x - x0) / (x1 - x0));
            }
        }
        p[p.len() - 1][1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A step down of 1 cm over a 2 cm ramp: level before, linear on it, level after; the
    /// default floor is 0 everywhere.
    #[test]
    fn a_profile_is_level_beyond_its_ends_and_linear_between_its_vertices() {
        let f = Floor::new(&[[1.0, 0.0], [1.02, -0.01]]).unwrap();
        assert_eq!(f.height(-5.0), 0.0);
        assert_eq!(f.height(1.0), 0.0);
        assert!((f.height(1.01) + 0.005).abs() < 1e-15);
        assert_eq!(f.height(1.02), -0.01);
        assert_eq!(f.height(9.0), -0.01);
        assert_eq!(Floor::default().height(3.0), 0.0);
        assert_eq!(f.height(f64::NAN), 0.0);
        assert_eq!(
            f.outline(0.0, 2.0),
            vec![[0.0, 0.0], [1.0, 0.0], [1.02, -0.01], [2.0, -0.01]]
        );
        assert_eq!(f.outline(1.5, 3.0), vec![[1.5, -0.01], [3.0, -0.01]]);
    }

    /// Bad vertices are refused, each with what is wrong.
    #[test]
    fn bad_profiles_are_refused() {
        let many = [[0.0, 0.0]; MAX_FLOOR_POINTS + 1];
        assert!(matches!(Floor::new(&many), Err(FloorError::TooMany { .. })));
        assert!(matches!(
            Floor::new(&[[0.0, f64::NAN]]),
            Err(FloorError::Vertex { index: 0, .. })
        ));
        assert!(matches!(
            Floor::new(&[[0.0, 0.0], [0.0, 0.01]]),
            Err(FloorError::Order { index: 1, .. })
        ));
        assert!(matches!(
            Floor::new(&[[0.0, 0.0], [0.01, 0.02]]),
            Err(FloorError::Slope { index: 1, .. })
        ));
    }
}
