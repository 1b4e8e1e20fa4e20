//! URDF roll-pitch-yaw to rotation matrix: R = Rz(yaw) · Ry(pitch) · Rx(roll)
//! (fixed axes x, y, z), with snapped sines/cosines.

use nalgebra::Matrix3;

use crate::chain::Transform;
use crate::model::Origin;
use crate::snapping::Snapper;
use crate::transform_algebra::from_parts;

/// R = Rz(y)·Ry(p)·Rx(r) (URDF rpy convention), angles snapped by `snapper`.
pub(crate) fn rotation_from_rpy(rpy: [f64; 3], snapper: &mut Snapper) -> Matrix3<f64> {
    let (cr, sr) = snapper.cos_sin(rpy[0]);
    let (cp, sp) = snapper.cos_sin(rpy[1]);
    let (cy, sy) = snapper.cos_sin(rpy[2]);
    Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// The transform of an `<origin>`: x_parent = R(rpy) x + xyz, all constants snapped.
pub(crate) fn origin_transform(origin: &Origin, snapper: &mut Snapper) -> Transform {
    let rotation = rotation_from_rpy(origin.rpy, snapper);
    let translation = origin.xyz.map(|v| snapper.unit_value(v));
    let mut t = from_parts(&rotation, &translation.into());
    snapper.transform(&mut t);
    t
}

/// R = Rz(y)·Ry(p)·Rx(r) (URDF rpy convention), unsnapped, row-major `[row][col]`.
pub fn rotation_from_rpy_row_major(rpy: [f64; 3]) -> [[f64; 3]; 3] {
    let r = rotation_from_rpy(rpy, &mut Snapper::new(0.0));
    [
        [r[(0, 0)], r[(0, 1)], r[(0, 2)]],
        [r[(1, 0)], r[(1, 1)], r[(1, 2)]],
        [r[(2, 0)], r[(2, 1)], r[(2, 2)]],
    ]
}

impl Transform {
    /// The transform of a URDF-style origin: x_parent = R(rpy)·x + xyz (no snapping).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Transform {
        Transform {
            rotation: rotation_from_rpy_row_major(rpy),
            translation: xyz,
        }
    }
}
