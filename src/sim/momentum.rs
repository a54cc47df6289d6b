//! The kinematic mode's momentum model: the project's kinematics give the floating base the
//! reaction of the prescribed joint motion. [`World::step_prescribed`] keeps the momentum
//! `h_O = [p; L_O]` (angular part about the world origin) that the external impulses change,
//! and sets the base velocity so that the robot carries it,
//! `nu_b = A_b^-1 (h_G - A_j qdot)` with `h_G = [p; L_O - c x p]`.

use std::path::Path;

use nalgebra::{DVector, Isometry3, Matrix6xX, Vector3, Vector6};
use rapier3d::prelude::*;
use rapier3d_urdf::urdf_rs;

use crate::kinematics::{
    BaseKind, BodyMotion, Data, LinkId, Model, base_velocity_for_momentum,
    centroidal_momentum_matrix, forward_kinematics, joint_motion,
};

use super::actuation::limited_velocity;
use super::contact_motion::ContactMotion;
use super::description::Description;
use super::error::SimError;
use super::rigid_robot::CompositeInertia;
use super::world::World;

/// The project's kinematic model of the robot, used in kinematic mode to shape the robot's
/// rigid body and to give the floating base the reaction of the prescribed joint motion
/// (see [`World::step`]).
pub(super) struct MomentumModel {
    /// The floating-base model, its joints in the description's order.
    pub(super) model: Model,
    /// Its evaluation buffers, at the current state after every physics step.
    pub(super) data: Data,
    /// The centroidal momentum matrix `A_G` (6 x nv) of the last configuration computed.
    a_g: Matrix6xX<f64>,
    /// Per body, its motion from the prescribed joint rates (the contact hook's input).
    joint_motion: Vec<BodyMotion>,
}

impl MomentumModel {
    /// The kinematic model of `urdf` (the simulator's URDF crate writes it back as text for
    /// the kinematics' parser), checked to share the description's joint order.
    pub(super) fn new(urdf: &urdf_rs::Robot, description: &Description) -> Result<Self, SimError> {
        let text = urdf_rs::write_to_string(urdf)
            .map_err(|e| SimError::Robot(format!("cannot write the URDF back: {e}")))?;
        let model = Model::from_urdf_str(&text, Path::new(&urdf.name), BaseKind::Floating)
            .map_err(|e| SimError::Robot(format!("momentum model: {e}")))?;
        let same_order = model
            .joint_names()
            .iter()
            .eq(description.joints.iter().map(|j| &j.name));
        if !same_order {
            return Err(SimError::Robot(
                "the kinematics' joint order differs from the simulator's".to_string(),
            ));
        }
        let data = Data::new(&model);
        let a_g = Matrix6xX::zeros(model.nv());
        Ok(Self {
            model,
            data,
            a_g,
            joint_motion: Vec::new(),
        })
    }

    /// The kinematics' link named `name`.
    pub(super) fn link(&self, name: &str) -> Result<LinkId, SimError> {
        self.model
            .link_id(name)
            .map_err(|e| SimError::Robot(format!("momentum model: {e}")))
    }

    /// Evaluates the robot with its base at `pose` and its joints at `q`: forward
    /// kinematics and `A_G`; returns the composite rigid body (mass `A_G[0, 0]`, inertia
    /// about the centre of mass the angular block of `A_G`'s base rotation columns).
    pub(super) fn evaluate(
        &mut self,
        pose: &Isometry3<f64>,
        q: &DVector<f64>,
    ) -> Result<CompositeInertia, SimError> {
        let configuration = crate::kinematics::Configuration {
            base_position: pose.translation.vector,
            base_orientation: pose.rotation,
            joints: q.clone(),
        };
        forward_kinematics(&self.model, &mut self.data, &configuration)
            .map_err(|e| SimError::Robot(format!("momentum model: {e}")))?;
        centroidal_momentum_matrix(&self.model, &mut self.data, &mut self.a_g);
        Ok(CompositeInertia {
            mass: self.a_g[(0, 0)],
            centre: self.data.com,
            inertia: self.a_g.fixed_view::<3, 3>(3, 3).into_owned(),
        })
    }
}

impl World {
    /// One control period in kinematic mode. The joints follow the command exactly,
    /// `q <- q + h qdot` per physics step with `qdot` limited so that no joint leaves its range
    /// within the period. Rapier simulates the robot as one rigid body of the current shape
    /// (`sim::rigid_robot`) under gravity, the contacts and the load's welds; the contact
    /// points carry the joint motion (`sim::contact_motion`). The floating base obeys the
    /// momentum balance of the articulated robot: the momentum `h_O = [p; L_O]` (angular
    /// part about the world origin) changes only by the external impulses, read as the
    /// change Rapier's step gives the rigid momentum of the body, and after every step the
    /// body takes the new shape and the base velocity is set so that the robot at its new
    /// configuration, joints moving at `qdot`, carries it:
    /// `nu_b = A_b^-1 (h_G - A_j qdot)` with `h_G = [p; L_O - c x p]`
    /// ([`base_velocity_for_momentum`]). At a change of `qdot` this is the impulse form of
    /// `M_bb a_b + M_bj qddot_j = 0`; between changes it gives the velocity-product terms of
    /// the floating-base equations of motion.
    pub(super) fn step_prescribed(&mut self) -> Result<(), SimError> {
        let period = self.config.control_period;
        let h = self.config.physics_step;
        let q = self.prescribed.0.clone();
        let qdot = DVector::from_iterator(
            q.len(),
            self.description
                .joints
                .iter()
                .enumerate()
                .map(|(k, j)| limited_velocity(j, q[k], self.command[k], period)),
        );
        let mut carried = match self.carried {
            Some(carried) => carried,
            None => {
                let (pose, v, w) = self.base_twist();
                let composite = self.momentum.evaluate(&pose, &q)?;
                let mut nu = DVector::zeros(6 + q.len());
                nu.fixed_rows_mut::<3>(0).copy_from(&v);
                nu.fixed_rows_mut::<3>(3).copy_from(&w);
                nu.rows_mut(6, q.len()).copy_from(&self.prescribed.1);
                let centroidal: Vector6<f64> = &self.momentum.a_g * nu;
                about_origin(&centroidal, &composite.centre)
            }
        };
        self.prescribed.1 = qdot;
        let (pose, _, _) = self.base_twist();
        let (mut rigid, mut composite) = self.carry_momentum(&pose, &carried)?;
        for _ in 0..self.config.substeps() {
            let m = &mut self.momentum;
            joint_motion(
                &m.model,
                &m.data,
                self.prescribed.1.as_slice(),
                &mut m.joint_motion,
            );
            let hooks = ContactMotion {
                step: h as Real,
                bodies: &self.momentum.joint_motion,
            };
            self.physics.step_with_events(&hooks, &());
            // The external impulses: what Rapier's step did to the rigid momentum (the
            // robot moved rigidly, so its composite inertia moved with it).
            let (pose, v, w) = self.base_twist();
            carried += composite.moved_to(&pose).momentum(&v, &w) - rigid;
            // The joints advance; the body takes the new shape and the base answers.
            self.prescribed.0 = &self.prescribed.0 + &self.prescribed.1 * h;
            (rigid, composite) = self.carry_momentum(&pose, &carried)?;
            if let Err(e) = self.after_physics_step() {
                self.carried = Some(carried);
                return Err(e);
            }
        }
        self.carried = Some(carried);
        Ok(())
    }

    /// Gives the robot's body the shape of the prescribed joint positions with its base at
    /// `pose`, sets the base velocity so that the robot, joints moving at the prescribed
    /// rates, carries the momentum `carried` (`[p; L_O]`), and returns the rigid momentum
    /// `A_b nu_b` of the new base velocity in the same form, and the composite rigid body.
    fn carry_momentum(
        &mut self,
        pose: &Isometry3<f64>,
        carried: &Vector6<f64>,
    ) -> Result<(Vector6<f64>, Composite), SimError> {
        let q = self.prescribed.0.clone();
        let inertia = self.momentum.evaluate(pose, &q)?;
        let robot = self.robot.rigid_robot_mut()?;
        robot.shape(&mut self.physics, &self.momentum.data, pose, &inertia);
        let com = inertia.centre;
        let centroidal = about_centre(carried, &com);
        let Some(base) =
            base_velocity_for_momentum(&self.momentum.a_g, &centroidal, &self.prescribed.1)
        else {
            return Err(SimError::Robot(
                "the base's composite inertia is singular (massless robot?)".to_string(),
            ));
        };
        let v_origin = Vector3::new(base[0], base[1], base[2]);
        let w = Vector3::new(base[3], base[4], base[5]);
        robot.set_twist(&mut self.physics, &v_origin, &w);
        let rigid: Vector6<f64> = self.momentum.a_g.fixed_columns::<6>(0) * base;
        let composite = Composite {
            body: inertia,
            pose: *pose,
        };
        Ok((about_origin(&rigid, &com), composite))
    }
}

/// The robot's composite rigid body and the base pose it belongs to.
#[derive(Debug, Clone, Copy)]
struct Composite {
    body: CompositeInertia,
    pose: Isometry3<f64>,
}

impl Composite {
    /// The same body after a rigid motion that takes the base to `pose`: the centre moves
    /// with the base, `c' = o' + R' R^T (c - o)`, and the inertia turns, `R' R^T I (R' R^T)^T`.
    fn moved_to(&self, pose: &Isometry3<f64>) -> Composite {
        let turn = (pose.rotation * self.pose.rotation.inverse()).to_rotation_matrix();
        let b = &self.body;
        let arm = turn * (b.centre - self.pose.translation.vector);
        Composite {
            body: CompositeInertia {
                mass: b.mass,
                centre: pose.translation.vector + arm,
                inertia: turn.matrix() * b.inertia * turn.matrix().transpose(),
            },
            pose: *pose,
        }
    }

    /// The momentum `[p; L_O]` (angular part about the world origin) of the body moving
    /// with the base twist `(v, w)` (`v` the base origin's velocity):
    /// `p = M (v + w x (c - o))`, `L_O = I w + c x p`.
    fn momentum(&self, v: &Vector3<f64>, w: &Vector3<f64>) -> Vector6<f64> {
        let b = &self.body;
        let p = (v + w.cross(&(b.centre - self.pose.translation.vector))) * b.mass;
        let l = b.inertia * w + b.centre.cross(&p);
        Vector6::new(p.x, p.y, p.z, l.x, l.y, l.z)
    }
}

/// Centroidal momentum `[p; L_c]` about the centre of mass `c` as `[p; L_O]` about the world
/// origin: `L_O = L_c + c x p`.
fn about_origin(h: &Vector6<f64>, c: &Vector3<f64>) -> Vector6<f64> {
    let p = h.fixed_rows::<3>(0).into_owned();
    let l = h.fixed_rows::<3>(3) + c.cross(&p);
    Vector6::new(p.x, p.y, p.z, l.x, l.y, l.z)
}

/// The inverse of [`about_origin`]: `L_c = L_O - c x p`.
fn about_centre(h: &Vector6<f64>, c: &Vector3<f64>) -> Vector6<f64> {
    let p = h.fixed_rows::<3>(0).into_owned();
    let l = h.fixed_rows::<3>(3) - c.cross(&p);
    Vector6::new(p.x, p.y, p.z, l.x, l.y, l.z)
}
