//! The tree's numeric body description (parents, joint frames, axes, lumped inertias,
//! written by build.rs from the same model the generated code was derived from) and its
//! scaling by the model-mismatch parameters `mass_scale[k]`, `inertia_scale[k]` and the
//! tip payload.

use crate::forward_dynamics::Payload;

/// One movable joint and the lumped body it moves, as in `urdf_model::ChainJoint`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainBody {
    /// The parent joint's body (`None`: mounted on the base); smaller than this index
    /// (depth-first order), so a serial chain has parent k − 1.
    pub parent: Option<usize>,
    /// Rotation from this joint's frame to the previous body frame at q = 0, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Origin of this joint's frame in the previous body frame at q = 0 [m].
    pub translation: [f64; 3],
    /// Unit joint axis in this joint's frame.
    pub axis: [f64; 3],
    /// Translation along (true) or rotation about (false) the axis.
    pub prismatic: bool,
    /// Body mass [kg].
    pub mass: f64,
    /// Centre of mass in the body frame [m].
    pub com: [f64; 3],
    /// Rotational inertia about the centre of mass, body axes, row-major [kg·m²].
    pub inertia: [[f64; 3]; 3],
}

/// Inertia of a body about its frame origin in the form the recursions use:
/// m, first moment h = m c, and Ī = I_c + m(|c|² 1 − c cᵀ) (parallel-axis theorem).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OriginInertia {
    /// Mass m [kg].
    pub mass: f64,
    /// First moment of mass h = m c [kg·m].
    pub first_moment: [f64; 3],
    /// Rotational inertia about the frame origin Ī, row-major [kg·m²].
    pub rotational: [[f64; 3]; 3],
}

impl OriginInertia {
    /// A body of mass `mass` with centre of mass `com` and inertia `inertia_com` about it.
    pub fn from_com(mass: f64, com: [f64; 3], inertia_com: &[[f64; 3]; 3]) -> Self {
        let c2 = com[0] * com[0] + com[1] * com[1] + com[2] * com[2];
        let rotational = std::array::from_fn(|row| {
            std::array::from_fn(|col| {
                let delta = if row == col { c2 } else { 0.0 };
                inertia_com[row][col] + mass * (delta - com[row] * com[col])
            })
        });
        OriginInertia {
            mass,
            first_moment: com.map(|c| mass * c),
            rotational,
        }
    }

    /// The sum of two inertias about the same origin (rigidly joined bodies).
    pub fn plus(&self, other: &OriginInertia) -> OriginInertia {
        OriginInertia {
            mass: self.mass + other.mass,
            first_moment: std::array::from_fn(|i| self.first_moment[i] + other.first_moment[i]),
            rotational: std::array::from_fn(|r| {
                std::array::from_fn(|c| self.rotational[r][c] + other.rotational[r][c])
            }),
        }
    }
}

/// The primary (tip) frame: the body carrying it (`None`: the base) and its offset on
/// that body (rotation row-major, translation).
pub type TipFrame = (Option<usize>, [[f64; 3]; 3], [f64; 3]);

/// The bodies of the plant: body k with m_k → `mass_scale[k]`·m_k (centre of mass kept),
/// I_c,k → `inertia_scale[k]`·I_c,k (rotational inertia about the centre of mass), and the
/// point payload added to the body carrying the tip frame, at `tip` · c_payload.
pub fn scaled_bodies<const N: usize>(
    bodies: &[ChainBody; N],
    tip: &TipFrame,
    mass_scale: &[f64; N],
    inertia_scale: &[f64; N],
    payload: &Payload,
) -> [OriginInertia; N] {
    let mut out: [OriginInertia; N] = std::array::from_fn(|k| {
        let body = &bodies[k];
        let inertia = body.inertia.map(|row| row.map(|x| inertia_scale[k] * x));
        OriginInertia::from_com(mass_scale[k] * body.mass, body.com, &inertia)
    });
    if let (true, (Some(body), rotation, translation)) = (payload.mass != 0.0, tip) {
        let c = std::array::from_fn(|row| {
            translation[row]
                + (0..3)
                    .map(|col| rotation[row][col] * payload.com[col])
                    .sum::<f64>()
        });
        let point = OriginInertia::from_com(payload.mass, c, &[[0.0; 3]; 3]);
        if let Some(carrier) = out.get_mut(*body) {
            *carrier = carrier.plus(&point);
        }
    }
    out
}
