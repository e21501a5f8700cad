//! Plane vector helpers for the profile constructions: points and directions as `(y, z)`
//! pairs in mm (the drawings' unit), angles in rad counter-clockwise from +y.

/// A point or direction `(y, z)`, mm.
pub(crate) type P = (f64, f64);

pub(crate) fn sub(a: P, b: P) -> P {
    (a.0 - b.0, a.1 - b.1)
}

pub(crate) fn add(a: P, b: P) -> P {
    (a.0 + b.0, a.1 + b.1)
}

pub(crate) fn scale(a: P, k: f64) -> P {
    (a.0 * k, a.1 * k)
}

pub(crate) fn unit(a: P) -> P {
    scale(a, 1.0 / a.0.hypot(a.1))
}

/// Direction of `a` (rad).
pub(crate) fn angle(a: P) -> f64 {
    a.1.atan2(a.0)
}

/// Unit vector at `a` rad.
pub(crate) fn heading(a: f64) -> P {
    (a.cos(), a.sin())
}

/// Intersection of the lines `p + t·d` and `q + u·e`.
pub(crate) fn intersect(p: P, d: P, q: P, e: P) -> P {
    let den = d.0 * e.1 - d.1 * e.0;
    let t = ((q.0 - p.0) * e.1 - (q.1 - p.1) * e.0) / den;
    add(p, scale(d, t))
}
