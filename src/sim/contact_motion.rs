//! The prescribed joint motion at the contacts (kinematic mode).
//!
//! In kinematic mode the robot is one rigid body whose shape is rewritten every physics step
//! (`sim::rigid_robot`): the joint motion reaches Rapier only as a change of shape between
//! steps. A contact, however, must see the velocity the contact point really has, rigid
//! motion plus joint motion, or friction would resist a foot that the joints keep still
//! while the base moves. This hook gives every contact of a robot collider the joint part of
//! the relative velocity: as the friction target (Rapier's solver contact
//! `tangent_velocity`, the "conveyor belt" velocity) and, along the normal, as the distance
//! the joint motion closes during the step (`dist`).

use nalgebra::Vector3;
use rapier3d::prelude::*;

use crate::kinematics::BodyMotion;

/// The joint-induced motion of the kinematics' bodies over one physics step, as a
/// [`PhysicsHooks`] for Rapier's contact modification. A robot collider names its body in
/// its `user_data` (`body + 1`; 0 for every other collider).
pub(crate) struct ContactMotion<'a> {
    /// The physics step, s.
    pub step: Real,
    /// Per body of the kinematics, its motion from the joint rates alone.
    pub bodies: &'a [BodyMotion],
}

impl ContactMotion<'_> {
    fn motion_at(
        &self,
        colliders: &ColliderSet,
        collider: ColliderHandle,
        point: Vector,
    ) -> Vector {
        let body = colliders.get(collider).map_or(0, |c| c.user_data as usize);
        let Some(motion) = body.checked_sub(1).and_then(|b| self.bodies.get(b)) else {
            return Vector::ZERO;
        };
        let p = Vector3::new(point.x as f64, point.y as f64, point.z as f64);
        let v = motion.velocity_at(&p);
        Vector::new(v.x as Real, v.y as Real, v.z as Real)
    }
}

impl PhysicsHooks for ContactMotion<'_> {
    /// Rapier's friction rows drive `(v1 - v2) . t + tangent_velocity . t` to zero (`v_i` the
    /// rigid velocity of the contact point on body i), so setting `tangent_velocity` to the
    /// joint part of the relative velocity, `u1 - u2`, makes friction act on the true relative
    /// velocity `(v1 + u1 - v2 - u2) . t`. Along the normal `n` (out of the first collider)
    /// the joint motion closes the gap by `(u1 - u2) . n h` during the step; it is taken off
    /// `dist`, so the contact pushes the rigid robot by what its joints press in.
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let (collider1, collider2) = (context.collider1, context.collider2);
        let colliders = context.colliders;
        let Some(manifold) = context.rigid_mut() else {
            return;
        };
        let normal = *manifold.normal;
        for contact in manifold.solver_contacts.iter_mut() {
            let relative = self.motion_at(colliders, collider1, contact.anchor1)
                - self.motion_at(colliders, collider2, contact.anchor2);
            contact.tangent_velocity = relative;
            contact.dist -= relative.dot(normal) * self.step;
        }
    }
}
