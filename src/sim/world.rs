//! The simulated world: building it from a URDF, an initial posture and a [`SimConfig`];
//! the controller interface `read_state` / `send_command` / `step`.

use std::collections::HashSet;
use std::path::Path;

use nalgebra::{
    DVector, Isometry3, Matrix3, Matrix6xX, Quaternion, Translation3, UnitQuaternion, Vector3,
    Vector6,
};
use rapier3d::prelude::*;
use rapier3d_urdf::urdf_rs;

use crate::kinematics::{
    BaseKind, Data, Model, Postures, base_velocity_for_momentum, centroidal_momentum_matrix,
    forward_kinematics,
};

use super::actuation::{advance_motor_targets, limited_velocity};
use super::config::{Actuation, BasePose, SimConfig};
use super::contact_motion::ContactMotion;
use super::description::{
    Description, actuated_joint_names, mesh_wheel_radius, resolve_mesh_paths,
};
use super::error::{PhysicsFailure, SimError};
use super::failure::{Snapshot, check};
use super::props::{insert_box, insert_ground, insert_load};
use super::robot::{ROBOT_GROUP, RobotMultibody, WORLD_GROUP, contact_hooks, to_iso, to_pose};
use super::state::RobotState;

/// How far a given start pose may put a wheel below the ground, m.
const GROUND_PENETRATION_TOLERANCE: f64 = 1e-3;

/// A foot: the body carrying the wheel and the wheel's ball collider.
#[derive(Debug, Clone, Copy)]
struct Foot {
    collider: ColliderHandle,
}

/// A link frame attached to a body.
#[derive(Debug, Clone, Copy)]
struct Frame {
    body: RigidBodyHandle,
    offset: Isometry3<f64>,
}

/// The Rapier world holding the robot, the ground, the optional load and the props.
///
/// The controller talks to it only through [`World::read_state`], [`World::send_command`]
/// and [`World::step`]; joint vectors follow the kinematics' coordinate order (actuated URDF
/// joints in depth-first order from the root, children in file order), see
/// [`World::joint_names`].
pub struct World {
    config: SimConfig,
    physics: PhysicsWorld,
    description: Description,
    robot: RobotMultibody,
    feet: Vec<Foot>,
    ground: Option<ColliderHandle>,
    momentum: MomentumModel,
    hands: Option<[Frame; 2]>,
    load: Option<RigidBodyHandle>,
    wheel_radius: f64,
    q0: DVector<f64>,
    command: DVector<f64>,
    motor_reference: DVector<f64>,
    /// Kinematic mode: the prescribed joint positions and rates (kinematics order).
    prescribed: (DVector<f64>, DVector<f64>),
    /// Kinematic mode: the momentum the robot carries, `[p; L_O]` (angular part about the
    /// world origin), once the first step has read it from the state.
    carried: Option<Vector6<f64>>,
    initial_height: f64,
    physics_steps: u64,
    failure: Option<PhysicsFailure>,
}

/// The project's kinematic model of the robot, used in kinematic mode to give the floating
/// base the reaction of the prescribed joint motion (see [`World::step`]).
struct MomentumModel {
    model: Model,
    data: Data,
    a_g: Matrix6xX<f64>,
}

impl MomentumModel {
    /// The kinematic model of `urdf` (the simulator's URDF crate writes it back as text for
    /// the kinematics' parser), checked to share the description's joint order.
    fn new(urdf: &urdf_rs::Robot, description: &Description) -> Result<Self, SimError> {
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
        Ok(Self { model, data, a_g })
    }
}

fn read_urdf(path: &Path) -> Result<urdf_rs::Robot, SimError> {
    let text = std::fs::read_to_string(path).map_err(|e| SimError::Urdf {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut robot = urdf_rs::read_from_string(&text).map_err(|e| SimError::Urdf {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    resolve_mesh_paths(&mut robot, path);
    Ok(robot)
}

/// Radius of the wheel collision of `link`: its URDF cylinder or sphere, else the extent
/// of its collision mesh about the axis of the joint that carries it.
fn wheel_radius_from_urdf(
    urdf: &urdf_rs::Robot,
    link: &urdf_rs::Link,
) -> Result<Option<f64>, SimError> {
    let primitive = link.collision.iter().find_map(|c| match c.geometry {
        urdf_rs::Geometry::Cylinder { radius, .. } | urdf_rs::Geometry::Sphere { radius } => {
            Some(radius)
        }
        _ => None,
    });
    if primitive.is_some() {
        return Ok(primitive);
    }
    let axis = urdf
        .joints
        .iter()
        .find(|j| j.child.link == link.name)
        .map_or(Vector3::z(), |j| Vector3::from(j.axis.xyz.0));
    mesh_wheel_radius(link, &axis)
}

impl World {
    /// Builds the world from the URDF file at `path` with the joints at `q0` (kinematics
    /// order; see [`World::from_robot`]).
    pub fn from_urdf_file(path: &Path, q0: &[f64], config: SimConfig) -> Result<Self, SimError> {
        Self::from_robot(&read_urdf(path)?, q0, config)
    }

    /// Builds the world: the robot as one multibody with a free-floating root (bodies that
    /// never sleep, self-contacts off), every foot a ball of the wheel radius at the wheel
    /// link origin, the base level at x = y = 0 with its height chosen so that the lowest
    /// wheel just touches the ground (`z_base = r - min_i z_wheel_i` for the base at the
    /// origin), all at rest; then the ground, the props and the load (centred between the
    /// hands, axes along the base's, attached to both hands by fixed joints).
    pub fn from_robot(
        urdf: &urdf_rs::Robot,
        q0: &[f64],
        config: SimConfig,
    ) -> Result<Self, SimError> {
        config.validate()?;
        let links: HashSet<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
        for (i, foot) in config.links.feet.iter().enumerate() {
            if !links.contains(foot.as_str()) {
                return Err(SimError::UnknownLink {
                    key: format!("links.feet[{i}]"),
                    link: foot.clone(),
                });
            }
        }
        if config.links.feet.is_empty() {
            return Err(SimError::InvalidConfig {
                key: "links.feet".to_string(),
                message: "the robot needs at least one foot".to_string(),
            });
        }
        match (&config.links.hands, &config.load) {
            (None, Some(_)) => {
                return Err(SimError::LoadWithoutHands(
                    "the configuration names no hand links (`links.hands`)".to_string(),
                ));
            }
            (Some(hands), load) => {
                for (i, hand) in hands.iter().enumerate() {
                    if !links.contains(hand.as_str()) {
                        return Err(if load.is_some() {
                            SimError::LoadWithoutHands(format!(
                                "the URDF has no link `{hand}` (`links.hands[{i}]`)"
                            ))
                        } else {
                            SimError::UnknownLink {
                                key: format!("links.hands[{i}]"),
                                link: hand.clone(),
                            }
                        });
                    }
                }
            }
            (None, None) => {}
        }
        let foot_link = |name: &str| urdf.links.iter().find(|l| l.name == name);
        let wheel_radius = match config.links.wheel_radius {
            Some(r) => r,
            None => match foot_link(&config.links.feet[0]) {
                Some(link) => wheel_radius_from_urdf(urdf, link)?,
                None => None,
            }
            .ok_or_else(|| SimError::InvalidConfig {
                key: "links.wheel_radius".to_string(),
                message: format!(
                    "wheel link `{}` has no cylinder, sphere or mesh collision to take the radius from; give it",
                    config.links.feet[0]
                ),
            })?,
        };
        // The wheels touch the ground through the simulator's ball colliders only.
        let mut robot = urdf.clone();
        for link in &mut robot.links {
            if config.links.feet.contains(&link.name) {
                link.collision.clear();
            }
        }
        let actuated: HashSet<&str> = urdf
            .joints
            .iter()
            .filter(|j| {
                matches!(
                    j.joint_type,
                    urdf_rs::JointType::Revolute
                        | urdf_rs::JointType::Continuous
                        | urdf_rs::JointType::Prismatic
                )
            })
            .map(|j| j.name.as_str())
            .collect();
        let mut frozen = HashSet::new();
        for (i, name) in config.frozen_joints.iter().enumerate() {
            if !actuated.contains(name.as_str()) {
                return Err(SimError::UnknownJoint {
                    key: format!("frozen_joints[{i}]"),
                    joint: name.clone(),
                });
            }
            frozen.insert(name.clone());
        }
        for joint in &urdf.joints {
            if config.links.feet.contains(&joint.child.link)
                && actuated.contains(joint.name.as_str())
            {
                frozen.insert(joint.name.clone());
            }
        }
        let description = Description::new(&robot, &frozen, q0, config.merge_fixed_links)?;
        for (k, joint) in description.joints.iter().enumerate() {
            if !q0[k].is_finite() {
                return Err(SimError::NonFiniteInput {
                    what: "initial joint positions".to_string(),
                    index: k,
                    joint: joint.name.clone(),
                    value: q0[k],
                });
            }
            if q0[k] < joint.lower || q0[k] > joint.upper {
                return Err(SimError::InitialOutOfRange {
                    joint: joint.name.clone(),
                    q: q0[k],
                    lower: joint.lower,
                    upper: joint.upper,
                });
            }
        }
        // Base height: lowest wheel centre one radius above the ground.
        let poses = description.body_poses(q0);
        let frame_pose = |link: &str| -> Result<Isometry3<f64>, SimError> {
            let (body, offset) = description
                .link_frames
                .get(link)
                .ok_or_else(|| SimError::Robot(format!("link `{link}` has no frame")))?;
            let body_pose = poses
                .get(body)
                .ok_or_else(|| SimError::Robot(format!("link `{body}` is not reachable")))?;
            Ok(body_pose * offset)
        };
        let mut lowest = f64::INFINITY;
        for foot in &config.links.feet {
            lowest = lowest.min(frame_pose(foot)?.translation.vector.z);
        }
        let base = match &config.base_pose {
            Some(pose) => {
                let [x, y, z] = pose.position;
                let [w, i, j, k] = pose.quaternion;
                Isometry3::from_parts(
                    Translation3::new(x, y, z),
                    UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k)),
                )
            }
            None => Isometry3::from_parts(
                Translation3::new(0.0, 0.0, wheel_radius - lowest),
                UnitQuaternion::identity(),
            ),
        };
        let initial_height = base.translation.vector.z;
        if config.ground {
            // A given base pose must not sink a wheel into the ground.
            for foot in &config.links.feet {
                let z = (base * frame_pose(foot)?).translation.vector.z - wheel_radius;
                if z < -GROUND_PENETRATION_TOLERANCE {
                    return Err(SimError::InvalidConfig {
                        key: "base_pose".to_string(),
                        message: format!(
                            "puts wheel `{foot}` {:.1} mm below the ground (wheel radius {wheel_radius} m); raise the base",
                            -z * 1e3
                        ),
                    });
                }
            }
        }
        let momentum = MomentumModel::new(urdf, &description)?;

        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(
            config.gravity[0] as Real,
            config.gravity[1] as Real,
            config.gravity[2] as Real,
        );
        physics.integration_parameters.dt = config.physics_step as Real;
        let parameters = &mut physics.integration_parameters;
        parameters.num_solver_iterations = config.solver_iterations;
        parameters.num_internal_pgs_iterations = config.pgs_iterations;
        parameters.num_internal_stabilization_iterations = config.stabilization_iterations;
        parameters.friction_in_bias_pass = config.friction_in_bias_pass;
        let robot = RobotMultibody::insert(
            &description,
            &base,
            q0,
            config.actuation,
            config.motor_gains,
            config.ground_friction,
            &mut physics,
        )?;
        let frame = |link: &str| -> Result<Frame, SimError> {
            let (body, offset) = description
                .link_frames
                .get(link)
                .ok_or_else(|| SimError::Robot(format!("link `{link}` has no frame")))?;
            let body = *robot
                .bodies
                .get(body)
                .ok_or_else(|| SimError::Robot(format!("link `{body}` has no body")))?;
            Ok(Frame {
                body,
                offset: *offset,
            })
        };
        for hull in &description.hulls {
            let body = *robot
                .bodies
                .get(&hull.body)
                .ok_or_else(|| SimError::Robot(format!("link `{}` has no body", hull.body)))?;
            physics.insert_collider(
                ColliderBuilder::new(hull.shape.clone())
                    .density(0.0)
                    .friction(config.ground_friction as Real)
                    .collision_groups(InteractionGroups::new(
                        ROBOT_GROUP,
                        WORLD_GROUP,
                        InteractionTestMode::And,
                    ))
                    .active_hooks(contact_hooks(config.actuation)),
                Some(body),
            );
        }
        let mut feet = Vec::with_capacity(config.links.feet.len());
        for foot in &config.links.feet {
            let f = frame(foot)?;
            let collider = physics.insert_collider(
                ColliderBuilder::ball(wheel_radius as Real)
                    .position(to_pose(&f.offset))
                    .density(0.0)
                    .friction(config.ground_friction as Real)
                    .collision_groups(InteractionGroups::new(
                        ROBOT_GROUP,
                        WORLD_GROUP,
                        InteractionTestMode::And,
                    ))
                    .active_hooks(contact_hooks(config.actuation)),
                Some(f.body),
            );
            feet.push(Foot { collider });
        }
        let ground = config
            .ground
            .then(|| insert_ground(&mut physics, config.ground_friction));
        for prop in &config.props {
            insert_box(&mut physics, prop);
        }
        let hands = match &config.links.hands {
            Some([left, right]) => Some([frame(left)?, frame(right)?]),
            None => None,
        };
        let load = match (&config.load, &hands) {
            (Some(load), Some(hands)) => {
                let pose_of = |f: &Frame| to_iso(physics.bodies[f.body].position()) * f.offset;
                let centre = (pose_of(&hands[0]).translation.vector
                    + pose_of(&hands[1]).translation.vector)
                    / 2.0;
                let pose = Isometry3::from_parts(Translation3::from(centre), base.rotation);
                Some(insert_load(
                    &mut physics,
                    load,
                    &pose,
                    [hands[0].body, hands[1].body],
                ))
            }
            _ => None,
        };
        // Rapier refreshes mass properties lazily, at the first step; the momentum reaction
        // of that step needs them now.
        let PhysicsWorld {
            bodies, colliders, ..
        } = &mut physics;
        for (_, body) in bodies.iter_mut() {
            body.recompute_mass_properties_from_colliders(colliders);
        }
        let n = description.joints.len();
        let q0 = DVector::from_column_slice(q0);
        Ok(Self {
            physics,
            description,
            robot,
            feet,
            ground,
            momentum,
            hands,
            load,
            wheel_radius,
            command: DVector::zeros(n),
            motor_reference: q0.clone(),
            prescribed: (q0.clone(), DVector::zeros(n)),
            carried: None,
            q0,
            initial_height,
            physics_steps: 0,
            failure: None,
            config,
        })
    }

    /// Builds the world from the URDF file `urdf` with the robot in the posture `posture` of
    /// the postures file `postures` (read by the kinematics, whose joint order this world
    /// checks it shares). The base starts at the posture's base pose when it gives one and
    /// `config.base_pose` is `None`.
    pub fn from_posture(
        urdf: &Path,
        postures: &Path,
        posture: &str,
        mut config: SimConfig,
    ) -> Result<Self, SimError> {
        let kin = |e: crate::kinematics::KinematicsError| SimError::Posture(e.to_string());
        let model = Model::from_urdf_file(urdf, BaseKind::Floating).map_err(kin)?;
        let all = Postures::read(postures).map_err(kin)?;
        let q0 = all.configuration(&model, posture).map_err(kin)?;
        if config.base_pose.is_none() && all.has_base(posture) {
            let p = q0.base_position;
            let r = q0.base_orientation.quaternion();
            config.base_pose = Some(BasePose {
                position: [p.x, p.y, p.z],
                quaternion: [r.w, r.i, r.j, r.k],
            });
        }
        let world = Self::from_urdf_file(urdf, q0.joints.as_slice(), config)?;
        if world.joint_names() != model.joint_names() {
            return Err(SimError::Robot(format!(
                "the simulator's joint order differs from the kinematics' for {}",
                urdf.display()
            )));
        }
        Ok(world)
    }

    /// Names of the actuated joints of the URDF at `path` in the kinematics' coordinate
    /// order (the order of `q0` for [`World::from_urdf_file`]).
    pub fn joint_names_of(path: &Path) -> Result<Vec<String>, SimError> {
        actuated_joint_names(&read_urdf(path)?)
    }

    /// The configuration the world was built with.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Names of the actuated joints in the kinematics' coordinate order: the order of every
    /// joint vector of this interface.
    pub fn joint_names(&self) -> Vec<&str> {
        self.description
            .joints
            .iter()
            .map(|j| j.name.as_str())
            .collect()
    }

    /// Per joint (kinematics order), whether it is frozen: held at its initial value, its
    /// command ignored. Wheel joints are always frozen.
    pub fn frozen_joints(&self) -> Vec<bool> {
        self.description.joints.iter().map(|j| j.frozen).collect()
    }

    /// Per joint (kinematics order), its URDF position range `(lower, upper)` (infinite for
    /// continuous joints).
    pub fn joint_limits(&self) -> Vec<(f64, f64)> {
        self.description
            .joints
            .iter()
            .map(|j| (j.lower, j.upper))
            .collect()
    }

    /// The initial joint positions.
    pub fn initial_q(&self) -> &DVector<f64> {
        &self.q0
    }

    /// The initial base height (wheels just touching the ground), m.
    pub fn initial_base_height(&self) -> f64 {
        self.initial_height
    }

    /// The wheel radius used for the foot contacts, m.
    pub fn wheel_radius(&self) -> f64 {
        self.wheel_radius
    }

    /// Number of physics steps simulated so far.
    pub fn physics_steps(&self) -> u64 {
        self.physics_steps
    }

    /// Simulated time, s (`physics_steps * physics_step`).
    pub fn time(&self) -> f64 {
        self.physics_steps as f64 * self.config.physics_step
    }

    /// The failure that stopped the run, if any.
    pub fn failure(&self) -> Option<&PhysicsFailure> {
        self.failure.as_ref()
    }

    /// Number of rigid bodies of the robot multibody (after merging fixed links).
    pub fn robot_body_count(&self) -> usize {
        self.robot.bodies.len()
    }

    /// Number of degrees of freedom of the robot multibody (6 for the free root plus the
    /// unfrozen joints).
    pub fn robot_dof_count(&self) -> usize {
        self.robot.multibody(&self.physics).map_or(6, |m| m.ndofs())
    }

    /// World pose of the frame of any link of the original URDF (merged links included), or
    /// `None` for an unknown link.
    pub fn link_pose(&self, link: &str) -> Option<Isometry3<f64>> {
        let (body, offset) = self.description.link_frames.get(link)?;
        let handle = self.robot.bodies.get(body)?;
        Some(to_iso(self.physics.bodies.get(*handle)?.position()) * offset)
    }

    fn frame_pose(&self, frame: &Frame) -> Isometry3<f64> {
        to_iso(self.physics.bodies[frame.body].position()) * frame.offset
    }

    fn joint_state(&self) -> (DVector<f64>, DVector<f64>) {
        if self.config.actuation == Actuation::Kinematic {
            return self.prescribed.clone();
        }
        let mut q = self.q0.clone();
        let mut qdot = DVector::zeros(q.len());
        self.robot.read_joints(&self.physics, &mut q, &mut qdot);
        (q, qdot)
    }

    /// The base pose and twist (base link origin's linear velocity, angular velocity, world
    /// axes), from the multibody's root link and generalized velocity (current after a step,
    /// unlike the rigid body's), the velocity moved from the root's centre of mass to its
    /// origin.
    fn base_twist(&self) -> (Isometry3<f64>, Vector3<f64>, Vector3<f64>) {
        let root = &self.physics.bodies[self.robot.root];
        let base_pose = to_iso(
            &self
                .robot
                .root_pose(&self.physics)
                .unwrap_or(*root.position()),
        );
        let (v_com, w) = self.robot.root_velocity(&self.physics).unwrap_or_else(|| {
            let (v, w) = (root.linvel(), root.angvel());
            (
                Vector3::new(v.x as f64, v.y as f64, v.z as f64),
                Vector3::new(w.x as f64, w.y as f64, w.z as f64),
            )
        });
        let r = base_pose.rotation * self.root_centre_of_mass();
        (base_pose, v_com - w.cross(&r), w)
    }

    /// The root body's centre of mass in its own frame.
    fn root_centre_of_mass(&self) -> Vector3<f64> {
        let local = self.physics.bodies[self.robot.root].local_center_of_mass();
        Vector3::new(local.x as f64, local.y as f64, local.z as f64)
    }

    /// The current state: base pose and twist (the linear velocity is that of the base link
    /// origin), joint positions and velocities, hand and load poses, foot contact forces.
    pub fn read_state(&self) -> RobotState {
        let (base_pose, v, w) = self.base_twist();
        let (q, qdot) = self.joint_state();
        let h = self.config.physics_step;
        let mut foot_forces = Vec::with_capacity(self.feet.len());
        let mut feet_in_contact = Vec::with_capacity(self.feet.len());
        for foot in &self.feet {
            let pair = self.ground.and_then(|ground| {
                self.physics
                    .narrow_phase
                    .contact_pair(foot.collider, ground)
            });
            let (force, contact) = match pair {
                Some(pair) => {
                    // `total_impulse` is the normal impulse along the manifold normal, which
                    // points out of the pair's first collider: the ground pushes the foot
                    // the other way.
                    let impulse = pair.total_impulse();
                    let sign = if pair.collider1 == foot.collider {
                        -1.0
                    } else {
                        1.0
                    };
                    let f = Vector3::new(impulse.x as f64, impulse.y as f64, impulse.z as f64)
                        * (sign / h);
                    (f, pair.has_any_active_contact())
                }
                None => (Vector3::zeros(), false),
            };
            foot_forces.push(force);
            feet_in_contact.push(contact);
        }
        RobotState {
            time: self.time(),
            base_pose,
            base_linear_velocity: v,
            base_angular_velocity: w,
            q,
            qdot,
            hands: self
                .hands
                .as_ref()
                .map(|[l, r]| [self.frame_pose(l), self.frame_pose(r)]),
            load_pose: self.load.map(|h| to_iso(self.physics.bodies[h].position())),
            foot_forces,
            feet_in_contact,
        }
    }

    /// Sets the joint-velocity command (kinematics order, one entry per actuated joint),
    /// held until the next call. Entries of frozen joints are ignored. The command is
    /// realized by the next [`World::step`]s: exactly in kinematic mode (clamped so that no
    /// joint leaves its range within a control period), through the joint motors otherwise.
    pub fn send_command(&mut self, qdot: &[f64]) -> Result<(), SimError> {
        let n = self.description.joints.len();
        if qdot.len() != n {
            return Err(SimError::Length {
                what: "joint velocity command".to_string(),
                got: qdot.len(),
                expected: n,
            });
        }
        for (k, (value, joint)) in qdot.iter().zip(&self.description.joints).enumerate() {
            if !value.is_finite() {
                return Err(SimError::NonFiniteInput {
                    what: "joint velocity command".to_string(),
                    index: k,
                    joint: joint.name.clone(),
                    value: *value,
                });
            }
            self.command[k] = if joint.frozen { 0.0 } else { *value };
        }
        Ok(())
    }

    /// Advances one control period (`control_period / physics_step` physics steps) under the
    /// current command. After every physics step the state is checked; the first failure
    /// (non-finite state, fall, joint beyond its limit) stops the run and is returned, naming
    /// the physics step, and every later call returns it again. The world keeps the state
    /// reached at that step.
    pub fn step(&mut self) -> Result<(), SimError> {
        if let Some(failure) = &self.failure {
            return Err(failure.clone().into());
        }
        if self.config.actuation == Actuation::Kinematic {
            return self.step_prescribed();
        }
        let h = self.config.physics_step;
        let velocities = self.command.clone();
        for _ in 0..self.config.substeps() {
            advance_motor_targets(
                &self.robot,
                &mut self.physics,
                &self.description.joints,
                &mut self.motor_reference,
                &velocities,
                h,
                self.config.motor_gains,
            );
            self.physics.step();
            self.after_physics_step()?;
        }
        Ok(())
    }

    /// One control period in kinematic mode. The joints follow the command exactly,
    /// `q <- q + h qdot` per physics step with `qdot` limited so that no joint leaves its range
    /// within the period, as prescribed joints ([`RobotMultibody::set_prescribed_positions`]):
    /// Rapier simulates the robot as one rigid body of the current shape under gravity and the
    /// contacts, whose contact points carry the joint motion (`sim::contact_motion`). The
    /// floating base obeys the momentum balance of the articulated robot: the momentum
    /// `h_O = [p; L_O]` (angular part about the world origin) changes only by the external
    /// impulses, read as the change Rapier's rigid step gives the rigid momentum `A_b nu_b`,
    /// and after every step the base velocity is set so that the robot at its new
    /// configuration, joints moving at `qdot`, carries it:
    /// `nu_b = A_b^-1 (h_G - A_j qdot)` with `h_G = [p; L_O - c x p]`
    /// ([`base_velocity_for_momentum`]). At a change of `qdot` this is the impulse form of
    /// `M_bb a_b + M_bj qddot_j = 0`; between changes it gives the velocity-product terms of
    /// the floating-base equations of motion.
    fn step_prescribed(&mut self) -> Result<(), SimError> {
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
                let com = self.momentum_matrix(&pose, &q)?;
                let mut nu = DVector::zeros(6 + q.len());
                nu.fixed_rows_mut::<3>(0).copy_from(&v);
                nu.fixed_rows_mut::<3>(3).copy_from(&w);
                nu.rows_mut(6, q.len()).copy_from(&self.prescribed.1);
                let centroidal: Vector6<f64> = &self.momentum.a_g * nu;
                about_origin(&centroidal, &com)
            }
        };
        self.prescribed.1 = qdot;
        let (pose, _, _) = self.base_twist();
        let (mut rigid, mut composite) = self.carry_momentum(&pose, &carried)?;
        for _ in 0..self.config.substeps() {
            let hooks = ContactMotion {
                step: h as Real,
                links: self
                    .robot
                    .joint_motion(&self.physics, self.prescribed.1.as_slice()),
            };
            self.physics.step_with_events(&hooks, &());
            // The root's drift correction (`correct_root_drift`), applied below with the
            // joints' advance in one forward kinematics.
            let shift = self.robot.root_drift(&self.physics, h);
            // The external impulses: what Rapier's step did to the rigid momentum (the
            // robot moved rigidly, so its composite inertia moved with it).
            let (mut pose, v, w) = self.base_twist();
            pose.translation.vector += shift;
            carried += composite.moved_to(&pose).momentum(&v, &w) - rigid;
            // The joints advance; the base answers.
            let q = &self.prescribed.0 + &self.prescribed.1 * h;
            self.robot.set_prescribed_positions_and_shift_root(
                q.as_slice(),
                &shift,
                &mut self.physics,
            )?;
            self.prescribed.0 = q;
            (rigid, composite) = self.carry_momentum(&pose, &carried)?;
            if let Err(e) = self.after_physics_step() {
                self.carried = Some(carried);
                return Err(e);
            }
        }
        self.carried = Some(carried);
        Ok(())
    }

    /// Counts a physics step and checks its state: on the first failure the world keeps it
    /// and returns it.
    fn after_physics_step(&mut self) -> Result<(), SimError> {
        self.physics_steps += 1;
        if self.config.actuation == Actuation::Motors {
            self.robot
                .correct_root_drift(&mut self.physics, self.config.physics_step)?;
        }
        let root = &self.physics.bodies[self.robot.root];
        let base = to_iso(root.position());
        let twist_finite = root.linvel().is_finite() && root.angvel().is_finite();
        let (q, qdot) = self.joint_state();
        let snapshot = Snapshot {
            step: self.physics_steps,
            time: self.time(),
            base: &base,
            twist_finite,
            q: &q,
            qdot: &qdot,
        };
        if let Some(failure) = check(
            &snapshot,
            &self.description.joints,
            self.initial_height,
            &self.config.fall,
            self.config.joint_limit_tolerance,
        ) {
            self.failure = Some(failure.clone());
            return Err(failure.into());
        }
        Ok(())
    }

    /// Computes the centroidal momentum matrix of the robot with its base at `pose` and its
    /// joints at `q` into the momentum model, and returns the centre of mass.
    fn momentum_matrix(
        &mut self,
        pose: &Isometry3<f64>,
        q: &DVector<f64>,
    ) -> Result<Vector3<f64>, SimError> {
        let m = &mut self.momentum;
        let configuration = crate::kinematics::Configuration {
            base_position: pose.translation.vector,
            base_orientation: pose.rotation,
            joints: q.clone(),
        };
        forward_kinematics(&m.model, &mut m.data, &configuration)
            .map_err(|e| SimError::Robot(format!("momentum model: {e}")))?;
        centroidal_momentum_matrix(&m.model, &mut m.data, &mut m.a_g);
        Ok(m.data.com)
    }

    /// Sets the base velocity so that the robot, base at `pose`, joints at the prescribed
    /// positions and moving at the prescribed rates, carries the momentum `carried`
    /// (`[p; L_O]`), and returns the rigid momentum `A_b nu_b` of the new base velocity in the
    /// same form, and the robot's composite rigid body.
    fn carry_momentum(
        &mut self,
        pose: &Isometry3<f64>,
        carried: &Vector6<f64>,
    ) -> Result<(Vector6<f64>, Composite), SimError> {
        let q = self.prescribed.0.clone();
        let com = self.momentum_matrix(pose, &q)?;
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
        // Rapier's free root joint carries the velocity of the root body's centre of mass.
        let r = pose.rotation * self.root_centre_of_mass();
        self.robot
            .set_root_velocity(&mut self.physics, &(v_origin + w.cross(&r)), &w)?;
        let rigid: Vector6<f64> = self.momentum.a_g.fixed_columns::<6>(0) * base;
        // A_b's rotation columns: linear rows M e_a x (c - o), angular rows I_G e_a.
        let composite = Composite {
            mass: self.momentum.a_g[(0, 0)],
            centre: com,
            inertia: self.momentum.a_g.fixed_view::<3, 3>(3, 3).into_owned(),
            pose: *pose,
        };
        Ok((about_origin(&rigid, &com), composite))
    }
}

/// The robot as one rigid body at its current shape: mass, centre of mass, inertia about
/// it (world axes), and the base pose they belong to.
#[derive(Debug, Clone, Copy)]
struct Composite {
    mass: f64,
    centre: Vector3<f64>,
    inertia: Matrix3<f64>,
    pose: Isometry3<f64>,
}

impl Composite {
    /// The same body after a rigid motion that takes the base to `pose`: the centre moves
    /// with the base, `c' = o' + R' R^T (c - o)`, and the inertia turns, `R' R^T I (R' R^T)^T`.
    fn moved_to(&self, pose: &Isometry3<f64>) -> Composite {
        let turn = (pose.rotation * self.pose.rotation.inverse()).to_rotation_matrix();
        let arm = turn * (self.centre - self.pose.translation.vector);
        Composite {
            mass: self.mass,
            centre: pose.translation.vector + arm,
            inertia: turn.matrix() * self.inertia * turn.matrix().transpose(),
            pose: *pose,
        }
    }

    /// The momentum `[p; L_O]` (angular part about the world origin) of the body moving
    /// with the base twist `(v, w)` (`v` the base origin's velocity):
    /// `p = M (v + w x (c - o))`, `L_O = I w + c x p`.
    fn momentum(&self, v: &Vector3<f64>, w: &Vector3<f64>) -> Vector6<f64> {
        let p = (v + w.cross(&(self.centre - self.pose.translation.vector))) * self.mass;
        let l = self.inertia * w + self.centre.cross(&p);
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

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;
    use crate::robot::RobotDescription;

    fn centauro(actuation: Actuation) -> World {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots/centauro");
        let urdf = dir.join("centauro.urdf");
        let config = SimConfig {
            actuation,
            ..SimConfig::for_robot(&RobotDescription::beside(&urdf).unwrap())
        };
        World::from_posture(&urdf, &dir.join("postures.yaml"), "home", config).unwrap()
    }

    /// The joint motion that the contact hook applies is the derivative of the link poses:
    /// every link's origin velocity and angular velocity from `joint_motion` match central
    /// differences of the poses the prescribed joints give at `q -/+ e qdot`.
    #[test]
    fn joint_motion_is_the_derivative_of_the_link_poses() {
        let mut world = centauro(Actuation::Kinematic);
        assert_eq!(world.robot_dof_count(), 6);
        let q = world.prescribed.0.clone();
        let n = q.len();
        let frozen = world.frozen_joints();
        let qdot = DVector::from_fn(n, |k, _| {
            if frozen[k] {
                0.0
            } else {
                0.3 * ((k as f64) * 1.7).sin() + 0.1
            }
        });
        let motion = world.robot.joint_motion(&world.physics, qdot.as_slice());
        assert_eq!(motion.len(), world.robot.bodies.len());
        let e = 1e-3;
        let poses = |world: &mut World, sign: f64| {
            let q = &q + &qdot * (sign * e);
            world
                .robot
                .set_prescribed_positions(q.as_slice(), &mut world.physics)
                .unwrap();
            motion
                .iter()
                .map(|m| to_iso(world.physics.bodies[m.body].position()))
                .collect::<Vec<_>>()
        };
        let (minus, plus) = (poses(&mut world, -1.0), poses(&mut world, 1.0));
        let mut moving = 0;
        for ((m, a), b) in motion.iter().zip(&minus).zip(&plus) {
            let linear = (b.translation.vector - a.translation.vector) / (2.0 * e);
            let angular = (b.rotation * a.rotation.inverse()).scaled_axis() / (2.0 * e);
            let v = Vector3::new(m.linear.x as f64, m.linear.y as f64, m.linear.z as f64);
            let w = Vector3::new(m.angular.x as f64, m.angular.y as f64, m.angular.z as f64);
            // f32 poses: differences of 2e-3 rad resolve rates to about 1e-4 relative.
            assert!(
                (linear - v).norm() < 2e-3 * (1.0 + v.norm()),
                "{linear} vs {v}"
            );
            assert!(
                (angular - w).norm() < 2e-3 * (1.0 + w.norm()),
                "{angular} vs {w}"
            );
            if w.norm() > 0.1 {
                moving += 1;
            }
        }
        assert!(moving > 20, "only {moving} links turn");
    }
}
