//! Body-frame reduction: the freedom that the modified Denavit–Hartenberg convention
//! uses, applied to a tree whose URDF frames were chosen for other reasons.
//!
//! Three constant reparameterisations leave every world pose, Jacobian, M, c and g
//! unchanged:
//! - **turning a body frame about its own joint axis** u by G = Rot(u, ψ):
//!   ^{p}T_k ← ^{p}T_k · G (G commutes with the joint's motion about or along u), the
//!   children's and task frames' transforms ← Gᵀ · T, the body inertia re-expressed;
//! - **a joint angle offset** θ on a revolute joint: ^{p}R_k = A · Rot(u, θ), so the
//!   constant part becomes A and the joint turns by q + θ (one addition in front of
//!   the joint's sin and cos);
//! - **sliding a body frame along its axis** by δ: p_k ← p_k + δ R_k u, the children's
//!   and frames' p ← p − δu, the centre of mass c ← c − δu; only residues are slid
//!   (at most `MAX_SLIDE`).
//!
//! A URDF that writes its right angles rounded (iCub: `rpy="1.5708 … -1.5708"`) has a
//! dense constant rotation at every joint. Choosing ψ so that the common normal of a
//! body's axis and its child's axis lies along a frame axis, and θ so that the child's
//! own rotation is a single planar rotation, gives the constant rotations exact zeros
//! that the derivations then skip. Each choice is kept only when it lowers a cost (the
//! number of rotation entries other than 0 and ±1, weighted above translation
//! components and the offset's arithmetic); a tree whose rotations are already
//! permutations (the Panda arm) or turns about the joints' own axes (UR5) is returned
//! unchanged.
//!
//! The rounding residues of the construction (entries within [`RESIDUE`] of 0 or ±1)
//! become exact: the model moves by at most that much.

use nalgebra::{Matrix3, Vector3};

use crate::chain::{Chain, ChainJointKind, Transform};
use crate::lumping::rotate_inertia;
use crate::transform_algebra::{from_parts, rotation_matrix, translation_vector};

/// Entries of a transformed rotation or translation within this of 0 or ±1 are set to
/// that value: the rounding residue of the construction (a few ulp of 1).
pub const RESIDUE: f64 = 1e-14;

/// The longest slide of a body frame along its axis that the reduction considers \[m\]:
/// slides only remove residues (iCub's 5.5e-8 m, a link length times a rounded angle).
/// A slide by a link length (DH's d = 0) saves about 3 % more operations on TIAGo, Talos
/// and Kinova, but moves the frame origin away from the body, and on Kinova's
/// ill-conditioned wrist (cond(M) ≈ 1e6) forward dynamics then differed from Pinocchio's
/// `aba` by 2.5e-12 instead of 1.4e-13 (tests/test_pinocchio_agreement.py).
const MAX_SLIDE: f64 = 1e-6;

/// Cost of one rotation entry other than 0 or ±1 (it multiplies everything the
/// transform carries across the joint).
const ROTATION_ENTRY_COST: usize = 3;
/// Cost of one nonzero translation component.
const TRANSLATION_ENTRY_COST: usize = 1;
/// Cost of a joint angle offset (one addition in front of its sin/cos), in the same units.
const ANGLE_OFFSET_COST: usize = 1;

/// A tree with reduced body frames.
#[derive(Clone, Debug, PartialEq)]
pub struct ReducedFrames {
    /// The same tree with turned and slid body frames and the joints' constant
    /// rotations `A`.
    pub chain: Chain,
    /// Per joint, (cos θ, sin θ) of its angle offset: the joint's rotation is
    /// Rot(u, q + θ). `None`: no offset.
    pub angle_offsets: Vec<Option<[f64; 2]>>,
    /// How many body frames were turned about their joint axes.
    pub turned_frames: usize,
    /// How many body frames were slid along their joint axes.
    pub slid_frames: usize,
}

/// Turns body frames about their joint axes, gives revolute joints angle offsets and
/// slides residues away, so that the constant transforms between bodies have as many
/// exact zeros as the geometry allows (see the module documentation). Parents are
/// processed before children.
pub fn reduce_body_frames(chain: &Chain) -> ReducedFrames {
    let mut chain = chain.clone();
    let mut angle_offsets = vec![None; chain.joints.len()];
    let (mut turned_frames, mut slid_frames) = (0, 0);
    for (k, angle_offset) in angle_offsets.iter_mut().enumerate() {
        let axis = chain.joints[k].axis;
        if let Some(turn) = best_frame_turn(&chain, k) {
            turn_body_frame(&mut chain, k, &turn);
            turned_frames += 1;
        }
        let joint = &mut chain.joints[k];
        if joint.kind == ChainJointKind::Revolute {
            let rotation = rotation_matrix(&joint.parent_to_joint);
            if let Some((cos_sin, reduced)) = best_angle_offset(&rotation, &axis) {
                joint.parent_to_joint =
                    from_parts(&reduced, &translation_vector(&joint.parent_to_joint));
                // An offset within the residue (such as 4e-22 rad, zeroing an entry
                // that small) leaves A equal to the rotation to rounding: A alone.
                if cos_sin[1].atan2(cos_sin[0]).abs() > RESIDUE {
                    *angle_offset = Some(cos_sin);
                }
            }
        }
        if let Some(slide) = best_frame_slide(&chain, k) {
            slide_body_frame(&mut chain, k, slide);
            slid_frames += 1;
        }
    }
    ReducedFrames {
        chain,
        angle_offsets,
        turned_frames,
        slid_frames,
    }
}

/// The rotation Rot(u, ψ) from (cos ψ, sin ψ) about a unit axis: exact planar entries
/// for ±x/±y/±z, Rodrigues' formula c·E + s·\[u\]× + (1 − c)·u uᵀ otherwise.
pub fn rotation_about(axis: &[f64; 3], cos: f64, sin: f64) -> Matrix3<f64> {
    let u = Vector3::from(*axis);
    let coordinate = (0..3).find(|&k| (0..3).all(|i| i == k || axis[i] == 0.0));
    match coordinate {
        Some(k) if axis[k].abs() == 1.0 => {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let s = sin * axis[k];
            let mut m = Matrix3::identity();
            m[(i, i)] = cos;
            m[(j, j)] = cos;
            m[(i, j)] = -s;
            m[(j, i)] = s;
            m
        }
        _ => Matrix3::identity() * cos + u.cross_matrix() * sin + u * u.transpose() * (1.0 - cos),
    }
}

/// Residues within [`RESIDUE`] of 0 or ±1 become exact.
fn clean(value: f64) -> f64 {
    for target in [0.0, 1.0, -1.0] {
        if (value - target).abs() <= RESIDUE {
            return target;
        }
    }
    value
}

fn clean_matrix(m: Matrix3<f64>) -> Matrix3<f64> {
    m.map(clean)
}

fn clean_vector(v: Vector3<f64>) -> Vector3<f64> {
    v.map(clean)
}

/// The placements body `k` carries: its children's `parent_to_joint`, then its task
/// frames' offsets.
fn placements_on(chain: &Chain, k: usize) -> impl Iterator<Item = &Transform> {
    let children = chain.joints.iter().filter(move |j| j.parent == Some(k));
    let frames = chain.frames.iter().filter(move |f| f.body == Some(k));
    children
        .map(|j| &j.parent_to_joint)
        .chain(frames.map(|f| &f.offset))
}

/// Replaces every placement body `k` carries (see [`placements_on`]) by `f` of it.
fn rewrite_placements_on(chain: &mut Chain, k: usize, f: impl Fn(&Transform) -> Transform) {
    for child in chain.joints.iter_mut().filter(|j| j.parent == Some(k)) {
        child.parent_to_joint = f(&child.parent_to_joint);
    }
    for frame in chain.frames.iter_mut().filter(|f| f.body == Some(k)) {
        frame.offset = f(&frame.offset);
    }
}

fn rotation_cost(m: &Matrix3<f64>) -> usize {
    m.iter()
        .filter(|v| !matches!(**v, 0.0 | 1.0 | -1.0))
        .count()
        * ROTATION_ENTRY_COST
}

fn translation_cost(v: &Vector3<f64>) -> usize {
    v.iter().filter(|x| **x != 0.0).count() * TRANSLATION_ENTRY_COST
}

/// The unit (cos ψ, sin ψ) pairs for which an entry that is affine in (cos ψ, sin ψ),
/// f = K + A c + B s, vanishes, from its values at ψ = 0, π and π/2 (none when
/// |K| > √(A² + B²) or the entry does not depend on ψ).
fn zeroing_angles(at_zero: f64, at_pi: f64, at_quarter: f64) -> Vec<[f64; 2]> {
    let k = 0.5 * (at_zero + at_pi);
    let a = 0.5 * (at_zero - at_pi);
    let b = at_quarter - k;
    let r = a.hypot(b);
    if r <= RESIDUE || k.abs() > r {
        return Vec::new();
    }
    if k == 0.0 {
        // A c + B s = 0: (c, s) ∝ (B, −A), either sign.
        let (c, s) = (b / r, -a / r);
        return vec![[c, s], [-c, -s]];
    }
    let phase = b.atan2(a);
    let spread = (-k / r).clamp(-1.0, 1.0).acos();
    [phase + spread, phase - spread]
        .iter()
        .map(|psi| [psi.cos(), psi.sin()])
        .collect()
}

/// Every (cos ψ, sin ψ) that zeroes some entry of `f(cos ψ, sin ψ)` (f affine in them).
fn candidate_angles(f: impl Fn(f64, f64) -> Matrix3<f64>) -> Vec<[f64; 2]> {
    let (at_zero, at_pi, at_quarter) = (f(1.0, 0.0), f(-1.0, 0.0), f(0.0, 1.0));
    at_zero
        .iter()
        .zip(at_pi.iter())
        .zip(at_quarter.iter())
        .flat_map(|((z, p), q)| zeroing_angles(*z, *p, *q))
        .collect()
}

/// The cost of a joint's constant rotation `rotation` after its best angle offset, and
/// that offset: ((cos θ, sin θ), A) with `rotation` = A · Rot(u, θ), when an offset
/// lowers the cost.
fn best_angle_offset(rotation: &Matrix3<f64>, axis: &[f64; 3]) -> Option<([f64; 2], Matrix3<f64>)> {
    let (as_is, best) = angle_offset_costs(rotation, axis);
    best.filter(|(cost, _, _)| *cost < as_is)
        .map(|(_, cos_sin, reduced)| (cos_sin, reduced))
}

/// An angle offset: its cost, (cos θ, sin θ) and the constant rotation A it leaves.
type OffsetChoice = (usize, [f64; 2], Matrix3<f64>);

/// The cost of a joint's constant rotation as it is, and its cheapest angle offset.
fn angle_offset_costs(rotation: &Matrix3<f64>, axis: &[f64; 3]) -> (usize, Option<OffsetChoice>) {
    let mut best: Option<OffsetChoice> = None;
    // A = R · Rot(u, −θ) for Rot(u, −θ) = (c, s): θ has (cos θ, sin θ) = (c, −s).
    for [c, s] in candidate_angles(|c, s| rotation * rotation_about(axis, c, s)) {
        let reduced = clean_matrix(rotation * rotation_about(axis, c, s));
        let cost = rotation_cost(&reduced) + ANGLE_OFFSET_COST;
        // Equal costs: the smaller offset (larger cos θ) keeps the signs of sin and cos.
        let better = |(b, [b_cos, _], _): &OffsetChoice| cost < *b || (cost == *b && c > *b_cos);
        if best.as_ref().is_none_or(better) {
            best = Some((cost, [c, -s], reduced));
        }
    }
    // A permutation times a small turn about the joint's own axis whose cosine rounds to
    // ±1 (UR5's `1.57079632679`: two entries ±4.9e-12, the rest exact) already costs
    // what an offset costs: its product with Rot(u, q) forms ε·cos q ± sin q directly.
    let own_axis_turn = best
        .as_ref()
        .is_some_and(|(_, _, reduced)| rotation_cost(reduced) == 0)
        && rotation_cost(rotation) <= 2 * ROTATION_ENTRY_COST;
    let as_is = if own_axis_turn {
        ANGLE_OFFSET_COST
    } else {
        rotation_cost(rotation)
    };
    (as_is, best)
}

/// A joint's rotation cost after its best angle offset (revolute), or as it is.
fn own_rotation_cost(rotation: &Matrix3<f64>, axis: &[f64; 3], kind: ChainJointKind) -> usize {
    if kind != ChainJointKind::Revolute {
        return rotation_cost(rotation);
    }
    let (as_is, best) = angle_offset_costs(rotation, axis);
    best.map_or(as_is, |(cost, _, _)| cost.min(as_is))
}

/// What turning body `k`'s frame by `turn` (G) costs: its own rotation R_k G (after its
/// best angle offset), its body inertia's nonzeros, and its children's and task frames'
/// transforms Gᵀ T.
fn turn_cost(chain: &Chain, k: usize, turn: &Matrix3<f64>) -> usize {
    let back = turn.transpose();
    let joint = &chain.joints[k];
    let own_rotation = clean_matrix(rotation_matrix(&joint.parent_to_joint) * turn);
    let own = own_rotation_cost(&own_rotation, &joint.axis, joint.kind);
    let body = rotate_inertia(&joint.body, turn);
    let body_entries = translation_cost(&clean_vector(Vector3::from(body.com)))
        + body
            .inertia
            .iter()
            .flatten()
            .filter(|v| clean(**v) != 0.0)
            .count();
    let children = chain
        .joints
        .iter()
        .filter(|j| j.parent == Some(k))
        .map(|child| {
            let rotation = clean_matrix(back * rotation_matrix(&child.parent_to_joint));
            let translation = clean_vector(back * translation_vector(&child.parent_to_joint));
            own_rotation_cost(&rotation, &child.axis, child.kind) + translation_cost(&translation)
        });
    let frames = chain
        .frames
        .iter()
        .filter(|f| f.body == Some(k))
        .map(|frame| {
            let rotation = clean_matrix(back * rotation_matrix(&frame.offset));
            let translation = clean_vector(back * translation_vector(&frame.offset));
            rotation_cost(&rotation) + translation_cost(&translation)
        });
    own + body_entries + children.chain(frames).sum::<usize>()
}

/// The turn G = Rot(u_k, ψ) of body `k`'s frame that lowers its children's and frames'
/// cost the most, if any does.
fn best_frame_turn(chain: &Chain, k: usize) -> Option<Matrix3<f64>> {
    let axis = chain.joints[k].axis;
    let without = turn_cost(chain, k, &Matrix3::identity());
    let mut candidates = Vec::new();
    for child in chain.joints.iter().filter(|j| j.parent == Some(k)) {
        let rotation = rotation_matrix(&child.parent_to_joint);
        let translation = translation_vector(&child.parent_to_joint);
        // Gᵀ = Rot(u, −ψ) = (c, s) acting from the left.
        candidates.extend(candidate_angles(|c, s| {
            rotation_about(&axis, c, s) * rotation
        }));
        candidates.extend(candidate_angles(|c, s| {
            let v = rotation_about(&axis, c, s) * translation;
            Matrix3::from_columns(&[v, v, v])
        }));
    }
    let mut best: Option<(usize, Matrix3<f64>)> = None;
    for [c, s] in candidates {
        // Gᵀ has (c, s), so G has (c, −s).
        let turn = rotation_about(&axis, c, -s);
        let cost = turn_cost(chain, k, &turn);
        // Equal costs: the smaller turn (larger cos ψ).
        let better =
            |(b, t): &(usize, Matrix3<f64>)| cost < *b || (cost == *b && turn.trace() > t.trace());
        if cost < without && best.as_ref().is_none_or(better) {
            best = Some((cost, turn));
        }
    }
    best.map(|(_, turn)| turn)
}

/// Turns body `k`'s frame by G: ^{p}T_k ← ^{p}T_k · G, children and frames ← Gᵀ · T,
/// the body inertia expressed in the new frame.
fn turn_body_frame(chain: &mut Chain, k: usize, turn: &Matrix3<f64>) {
    let back = turn.transpose();
    let joint = &mut chain.joints[k];
    joint.parent_to_joint = from_parts(
        &(rotation_matrix(&joint.parent_to_joint) * turn),
        &translation_vector(&joint.parent_to_joint),
    );
    joint.body = rotate_inertia(&joint.body, turn);
    rewrite_placements_on(chain, k, |t| {
        from_parts(
            &clean_matrix(back * rotation_matrix(t)),
            &clean_vector(back * translation_vector(t)),
        )
    });
}

/// What sliding body `k`'s frame by δ along its axis u costs in translation components:
/// its own translation p_k + δ R_k u, its children's and frames' p − δ u, and its centre
/// of mass c − δ u.
fn slide_cost(chain: &Chain, k: usize, slide: f64) -> usize {
    let joint = &chain.joints[k];
    let u = Vector3::from(joint.axis);
    let own = translation_vector(&joint.parent_to_joint)
        + rotation_matrix(&joint.parent_to_joint) * u * slide;
    let below = placements_on(chain, k)
        .map(|t| translation_cost(&clean_vector(translation_vector(t) - u * slide)));
    let com = clean_vector(Vector3::from(joint.body.com) - u * slide);
    translation_cost(&clean_vector(own)) + below.sum::<usize>() + translation_cost(&com)
}

/// The slide δ of body `k`'s frame along its joint axis that zeroes the most translation
/// components (its own, its children's and frames' and its centre of mass's), if any.
fn best_frame_slide(chain: &Chain, k: usize) -> Option<f64> {
    let joint = &chain.joints[k];
    let u = Vector3::from(joint.axis);
    let along = rotation_matrix(&joint.parent_to_joint) * u;
    let own = translation_vector(&joint.parent_to_joint);
    // Only components the axis has a sizeable share of: dividing by a residue such as
    // 1e-11 would slide the frame by kilometres and lose the digits of everything else.
    let mut candidates: Vec<f64> = (0..3)
        .filter(|&i| along[i].abs() >= 0.1)
        .map(|i| -own[i] / along[i])
        .collect();
    for p in placements_on(chain, k).map(translation_vector) {
        candidates.extend((0..3).filter(|&i| u[i].abs() >= 0.1).map(|i| p[i] / u[i]));
    }
    let without = slide_cost(chain, k, 0.0);
    let mut best: Option<(usize, f64)> = None;
    // Residues only (MAX_SLIDE).
    for slide in candidates
        .into_iter()
        .filter(|d| *d != 0.0 && d.abs() <= MAX_SLIDE)
    {
        let cost = slide_cost(chain, k, slide);
        if cost < without && best.is_none_or(|(b, _)| cost < b) {
            best = Some((cost, slide));
        }
    }
    best.map(|(_, slide)| slide)
}

/// Slides body `k`'s frame by δ along its axis u: p_k ← p_k + δ R_k u; children's and
/// frames' p ← p − δ u; the centre of mass c ← c − δ u (inertia about it unchanged).
fn slide_body_frame(chain: &mut Chain, k: usize, slide: f64) {
    let joint = &mut chain.joints[k];
    let u = Vector3::from(joint.axis);
    let rotation = rotation_matrix(&joint.parent_to_joint);
    let own = clean_vector(translation_vector(&joint.parent_to_joint) + rotation * u * slide);
    joint.parent_to_joint = from_parts(&rotation, &own);
    let com = clean_vector(Vector3::from(joint.body.com) - u * slide);
    joint.body.com = [com[0], com[1], com[2]];
    rewrite_placements_on(chain, k, |t| {
        from_parts(
            &rotation_matrix(t),
            &clean_vector(translation_vector(t) - u * slide),
        )
    });
}
