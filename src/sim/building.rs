//! Building a [`World`]: from a URDF file, a parsed URDF with initial joint positions, or a
//! named posture. [`World::from_robot`] is the list of the steps below: the configuration's
//! links checked against the URDF, the wheel radius, the simulator's description of the
//! robot, the base's start pose, the momentum model, the physics world, and the robot, its
//! collision hulls, feet, ground, props and load inserted into it.

use std::collections::HashSet;
use std::path::Path;

use nalgebra::{DVector, Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use rapier3d_urdf::urdf_rs;

use crate::kinematics::{BaseKind, Model, Postures, link_pose};
use crate::sides::Sides;

use super::config::{Actuation, BasePose, LoadConfig, SimConfig};
use super::description::{
    Description, actuated_joint_names, mesh_wheel_radius, resolve_mesh_paths,
};
use super::error::SimError;
use super::momentum::MomentumModel;
use super::props::{insert_box, insert_ground, insert_load, weld_to_bodies};
use super::rigid_robot::RigidRobot;
use super::robot::{Insertion, RobotMultibody, robot_collider, to_iso, to_pose};
use super::world::{Foot, RobotBody, World};

/// How far a given start pose may put a wheel below the ground, m.
const GROUND_PENETRATION_TOLERANCE: f64 = 1e-3;

/// Reads the URDF file at `path`, its mesh file names made paths ([`resolve_mesh_paths`]).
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
        check_links(urdf, &config)?;
        let wheel_radius = wheel_radius_for(urdf, &config)?;
        let description = describe(urdf, q0, &config)?;
        let base = start_pose(&description, q0, &config, wheel_radius)?;
        let mut momentum = MomentumModel::new(urdf, &description)?;
        let mut physics = physics_world(&config);
        let q0 = DVector::from_column_slice(q0);
        let (mut robot, feet) = insert_robot(
            &description,
            &mut momentum,
            &base,
            &q0,
            &config,
            wheel_radius,
            &mut physics,
        )?;
        let ground = config
            .ground
            .then(|| insert_ground(&mut physics, config.ground_friction));
        for prop in &config.props {
            insert_box(&mut physics, prop);
        }
        let hands = config.links.hands.clone();
        let load = match (&config.load, &hands) {
            (Some(load), Some(hands)) => Some(attach_load(
                load,
                hands,
                &description,
                &momentum,
                &base,
                &mut robot,
                &mut physics,
            )?),
            _ => None,
        };
        if let RobotBody::Rigid(rigid) = &mut robot {
            let inertia = momentum.evaluate(&base, &q0)?;
            rigid.shape(&mut physics, &momentum.data, &base, &inertia);
        }
        refresh_mass_properties(&mut physics);
        let n = description.joints.len();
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
            initial_height: base.translation.vector.z,
            physics_steps: 0,
            failure: None,
            joint_gaps: None,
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
}

/// Checks that the links the configuration names are links of `urdf`: at least one foot,
/// every foot, and every hand (a missing hand is [`SimError::LoadWithoutHands`] when there
/// is a load, which also needs hands named at all).
fn check_links(urdf: &urdf_rs::Robot, config: &SimConfig) -> Result<(), SimError> {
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
            for (side, hand) in hands.iter() {
                if !links.contains(hand.as_str()) {
                    let key = format!("links.hands.{}", side.as_str());
                    return Err(if load.is_some() {
                        SimError::LoadWithoutHands(format!(
                            "the URDF has no link `{hand}` (`{key}`)"
                        ))
                    } else {
                        SimError::UnknownLink {
                            key,
                            link: hand.clone(),
                        }
                    });
                }
            }
        }
        (None, None) => {}
    }
    Ok(())
}

/// The wheel radius: the configuration's `links.wheel_radius`, else that of the first
/// foot's collision ([`wheel_radius_from_urdf`]).
fn wheel_radius_for(urdf: &urdf_rs::Robot, config: &SimConfig) -> Result<f64, SimError> {
    if let Some(r) = config.links.wheel_radius {
        return Ok(r);
    }
    let foot = &config.links.feet[0];
    match urdf.links.iter().find(|l| l.name == *foot) {
        Some(link) => wheel_radius_from_urdf(urdf, link)?,
        None => None,
    }
    .ok_or_else(|| SimError::InvalidConfig {
        key: "links.wheel_radius".to_string(),
        message: format!(
            "wheel link `{foot}` has no cylinder, sphere or mesh collision to take the radius from; give it"
        ),
    })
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

/// The simulator's description of `urdf` ([`Description::new`]) with the joints at `q0`:
/// the feet's own collisions removed (the wheels touch the ground through the simulator's
/// ball colliders only), the frozen joints of [`frozen_joints`], `q0` checked finite and
/// within the joint ranges.
fn describe(
    urdf: &urdf_rs::Robot,
    q0: &[f64],
    config: &SimConfig,
) -> Result<Description, SimError> {
    let mut robot = urdf.clone();
    for link in &mut robot.links {
        if config.links.feet.contains(&link.name) {
            link.collision.clear();
        }
    }
    let frozen = frozen_joints(urdf, config)?;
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
    Ok(description)
}

/// The joints held at their initial value: the configuration's `frozen_joints` (each an
/// actuated joint of `urdf`) and every actuated joint that carries a foot (the wheels).
fn frozen_joints(urdf: &urdf_rs::Robot, config: &SimConfig) -> Result<HashSet<String>, SimError> {
    let actuated: HashSet<&str> = urdf
        .joints
        .iter()
        .filter(|j| super::description::is_actuated(j))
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
        if config.links.feet.contains(&joint.child.link) && actuated.contains(joint.name.as_str()) {
            frozen.insert(joint.name.clone());
        }
    }
    Ok(frozen)
}

/// The base's start pose: the configuration's `base_pose`, else level at x = y = 0 with the
/// lowest wheel centre one radius above the ground, `z_base = r - min_i z_wheel_i` (wheel
/// heights with the base at the origin and the joints at `q0`). With a ground, a given pose
/// must not sink a wheel more than [`GROUND_PENETRATION_TOLERANCE`] into it.
fn start_pose(
    description: &Description,
    q0: &[f64],
    config: &SimConfig,
    wheel_radius: f64,
) -> Result<Isometry3<f64>, SimError> {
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
    if config.ground {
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
    Ok(base)
}

/// An empty physics world with the configuration's gravity, physics step and solver
/// iterations.
fn physics_world(config: &SimConfig) -> PhysicsWorld {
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
    physics
}

/// Inserts the robot and its feet (a ball of the wheel radius at every foot link's origin):
/// in kinematic mode one rigid body carrying every collider (the kinematics evaluated at
/// `base`, `q0` for the load's placement), in motors mode the multibody with the mesh
/// hulls on the bodies that carry them.
fn insert_robot(
    description: &Description,
    momentum: &mut MomentumModel,
    base: &Isometry3<f64>,
    q0: &DVector<f64>,
    config: &SimConfig,
    wheel_radius: f64,
    physics: &mut PhysicsWorld,
) -> Result<(RobotBody, Vec<Foot>), SimError> {
    let ball = |offset: &Isometry3<f64>| {
        robot_collider(
            ColliderBuilder::ball(wheel_radius as Real).position(to_pose(offset)),
            config.ground_friction,
            config.actuation,
        )
    };
    let mut feet = Vec::with_capacity(config.links.feet.len());
    if config.actuation == Actuation::Kinematic {
        momentum.evaluate(base, q0)?;
        let mut robot =
            RigidRobot::insert(description, momentum, base, config.ground_friction, physics)?;
        for foot in &config.links.feet {
            let link = momentum.link(foot)?;
            let collider = ball(&Isometry3::identity()).build();
            let model = &momentum.model;
            let collider = robot.attach(model, physics, collider, link, Isometry3::identity());
            feet.push(Foot { collider });
        }
        return Ok((RobotBody::Rigid(robot), feet));
    }
    let at = Insertion {
        base,
        q0: q0.as_slice(),
        gains: config.motor_gains,
        wheel_friction: config.ground_friction,
        feet: &config.links.feet,
        split: config.multibody_split,
    };
    let robot = RobotMultibody::insert(description, at, physics)?;
    for hull in &description.hulls {
        let body = *robot
            .bodies
            .get(&hull.body)
            .ok_or_else(|| SimError::Robot(format!("link `{}` has no body", hull.body)))?;
        physics.insert_collider(
            robot_collider(
                ColliderBuilder::new(hull.shape.clone()),
                config.ground_friction,
                config.actuation,
            ),
            Some(body),
        );
    }
    for foot in &config.links.feet {
        let f = body_frame(description, &robot, foot)?;
        let collider = physics.insert_collider(ball(&f.offset), Some(f.body));
        feet.push(Foot { collider });
    }
    Ok((RobotBody::Articulated(robot), feet))
}

/// A link frame on a body of the multibody.
struct Frame {
    /// The body carrying the link.
    body: RigidBodyHandle,
    /// The link frame's pose in the body's frame.
    offset: Isometry3<f64>,
}

/// The frame of `link` (any link of the original URDF) on the body of the inserted robot
/// that carries it.
fn body_frame(
    description: &Description,
    robot: &RobotMultibody,
    link: &str,
) -> Result<Frame, SimError> {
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
}

/// Inserts the load held by the `hands`: centred between them, its axes along the base's
/// ([`insert_load`]), welded to both by fixed joints keeping the current relative poses: to
/// the hand bodies of the multibody, or to the robot's rigid body with frames that follow the
/// hands.
fn attach_load(
    load: &LoadConfig,
    hands: &Sides<String>,
    description: &Description,
    momentum: &MomentumModel,
    base: &Isometry3<f64>,
    robot: &mut RobotBody,
    physics: &mut PhysicsWorld,
) -> Result<RigidBodyHandle, SimError> {
    let hand_pose = |robot: &RobotBody, physics: &PhysicsWorld, link: &str| match robot {
        RobotBody::Articulated(robot) => body_frame(description, robot, link)
            .map(|f| to_iso(physics.bodies[f.body].position()) * f.offset),
        RobotBody::Rigid(_) => momentum.link(link).map(|id| *link_pose(&momentum.data, id)),
    };
    let centre = (hand_pose(robot, physics, &hands.right)?.translation.vector
        + hand_pose(robot, physics, &hands.left)?.translation.vector)
        / 2.0;
    let pose = Isometry3::from_parts(Translation3::from(centre), base.rotation);
    let body = insert_load(physics, load, &pose);
    match robot {
        RobotBody::Articulated(multibody) => {
            let bodies = Sides::new(
                body_frame(description, multibody, &hands.right)?.body,
                body_frame(description, multibody, &hands.left)?.body,
            );
            weld_to_bodies(physics, body, bodies);
        }
        RobotBody::Rigid(rigid) => {
            for (_, hand) in hands.iter() {
                rigid.weld(physics, &momentum.data, momentum.link(hand)?, body);
            }
        }
    }
    Ok(body)
}

/// Computes every body's mass properties from its colliders. Rapier refreshes them lazily,
/// at the first step; the momentum reaction of that step needs them now.
fn refresh_mass_properties(physics: &mut PhysicsWorld) {
    let PhysicsWorld {
        bodies, colliders, ..
    } = physics;
    for (_, body) in bodies.iter_mut() {
        body.recompute_mass_properties_from_colliders(colliders);
    }
}
