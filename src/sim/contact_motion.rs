//! The prescribed joint motion at the contacts (kinematic mode).
//!
//! In kinematic mode the robot's joints are fixed multibody joints whose frames are rewritten
//! every physics step (`RobotMultibody::set_prescribed_positions`): Rapier simulates the
//! robot as one rigid body of the current shape, and the joint motion reaches it only as a
//! change of shape between steps. A contact, however, must see the velocity the contact point
//! really has, rigid motion plus joint motion, or friction would resist a foot that the
//! joints keep still while the base moves. This hook gives every contact of a robot collider
//! the joint part of the relative velocity: as the friction target (Rapier's solver contact
//! `tangent_velocity`, the "conveyor belt" velocity) and, along the normal, as the distance
//! the joint motion closes during the step (`dist`).

use rapier3d::prelude::*;

use super::robot::LinkMotion;

/// The joint-induced velocity of the robot's links over one physics step, as a
/// [`PhysicsHooks`] for Rapier's contact modification.
pub(crate) struct ContactMotion {
    /// The physics step, s.
    pub step: Real,
    /// Per robot link, its velocity from the joint motion alone.
    pub links: Vec<LinkMotion>,
}

impl ContactMotion {
    fn motion_at(&self, body: Option<RigidBodyHandle>, point: Vector) -> Vector {
        body.and_then(|b| self.links.iter().find(|l| l.body == b))
            .map_or(Vector::ZERO, |l| l.at(point))
    }
}

impl PhysicsHooks for ContactMotion {
    /// Rapier's friction rows drive `(v1 - v2) . t + tangent_velocity . t` to zero (`v_i` the
    /// rigid velocity of the contact point on body i), so setting `tangent_velocity` to the
    /// joint part of the relative velocity, `u1 - u2`, makes friction act on the true relative
    /// velocity `(v1 + u1 - v2 - u2) . t`. Along the normal `n` (out of the first collider)
    /// the joint motion closes the gap by `(u1 - u2) . n h` during the step; it is taken off
    /// `dist`, so the contact pushes the rigid robot by what its joints press in.
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let (body1, body2) = (context.rigid_body1, context.rigid_body2);
        let Some(manifold) = context.rigid_mut() else {
            return;
        };
        let normal = *manifold.normal;
        for contact in manifold.solver_contacts.iter_mut() {
            let relative =
                self.motion_at(body1, contact.anchor1) - self.motion_at(body2, contact.anchor2);
            contact.tangent_velocity = relative;
            contact.dist -= relative.dot(normal) * self.step;
        }
    }
}
