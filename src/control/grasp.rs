//! The relative grasp of a rigid load held by two hands (method.md section 6.11): the
//! relative-pose task that the welded load demands, and the box that bounds the hands'
//! common point.

use nalgebra::{
    DMatrix, DVector, Isometry3, Matrix3, Matrix3xX, Matrix6xX, UnitQuaternion, Vector3,
};

use super::task::Task;

/// The pose the two hands keep relative to each other and the box their common point stays
/// in, fixed at the start of a run. Hand 0 is the reference hand: the relative pose is hand
/// 1's pose in hand 0's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RelativeGrasp {
    /// Hand 1's position in hand 0's frame, `R_0^T (p_1 - p_0)`.
    pub position: Vector3<f64>,
    /// Hand 1's orientation in hand 0's frame, `R_0^T R_1`.
    pub rotation: UnitQuaternion<f64>,
    /// The common point `c = (p_0 + p_1) / 2` at the start, world.
    pub common_start: Vector3<f64>,
    /// How far `c` may move from `common_start` along each world axis, m.
    pub bound: f64,
    /// How far the hands' common orientation may turn from its start about each world
    /// axis (components of the rotation vector), rad.
    pub rotation_bound: f64,
    /// The hands' orientations at the start.
    pub start_rotations: [UnitQuaternion<f64>; 2],
}

impl RelativeGrasp {
    /// The grasp of hands at `positions` and `rotations` (hand 0 first), with the common
    /// point bounded by `bound` along each axis.
    pub fn new(
        positions: &[Vector3<f64>; 2],
        rotations: &[UnitQuaternion<f64>; 2],
        bound: f64,
        rotation_bound: f64,
    ) -> RelativeGrasp {
        RelativeGrasp {
            position: rotations[0].inverse() * (positions[1] - positions[0]),
            rotation: rotations[0].inverse() * rotations[1],
            common_start: 0.5 * (positions[0] + positions[1]),
            bound,
            rotation_bound,
            start_rotations: *rotations,
        }
    }

    /// The relative-pose error of hands at `positions` and `rotations`: the distance of
    /// hand 1 from where the relative pose puts it, `|R_0 p_rel,ref - (p_1 - p_0)|` (m), and
    /// the angle of `R_0 R_rel,ref R_1^T` (rad).
    pub fn error(
        &self,
        positions: &[Vector3<f64>],
        rotations: &[UnitQuaternion<f64>],
    ) -> (f64, f64) {
        let (e_p, e_r) = self.error_vectors(positions, rotations);
        (e_p.norm(), e_r.norm())
    }

    fn error_vectors(
        &self,
        positions: &[Vector3<f64>],
        rotations: &[UnitQuaternion<f64>],
    ) -> (Vector3<f64>, Vector3<f64>) {
        let e_p = rotations[0] * self.position - (positions[1] - positions[0]);
        let e_r = (rotations[0] * self.rotation * rotations[1].inverse()).scaled_axis();
        (e_p, e_r)
    }
}

/// The relative-pose task of two hands gripping one rigid load, written into `out`
/// (6 rows, world axes). With `d = p_1 - p_0` and the hands' point Jacobians `J_h = [J_v,h;
/// J_w,h]`, the velocity of hand 1 relative to hand 0's frame, in world axes, is
/// `R_0 d/dt(R_0^T d) = v_1 - v_0 - w_0 x d`, and the relative angular velocity `w_1 - w_0`,
/// so
///
/// `J_rel = [J_v,1 - J_v,0 + [d]x J_w,0 ; J_w,1 - J_w,0]`
///
/// (`[d]x` the cross-product matrix; the base columns vanish: moving the whole robot does
/// not change the relative pose). The desired velocity is `K_x [R_0 p_rel,ref - d ;
/// log(R_0 R_rel,ref R_1^T)]`, the rotation vector in world axes. The task takes the place
/// of the hands' position task in the hierarchy: the load's two fixed joints admit no
/// other relative motion.
pub fn relative_pose_task(
    jacobians: &[Matrix6xX<f64>],
    positions: &[Vector3<f64>],
    rotations: &[UnitQuaternion<f64>],
    grasp: &RelativeGrasp,
    k_x: f64,
    out: &mut Task,
) {
    let dim = jacobians[0].ncols();
    out.reset(6, dim);
    let d = positions[1] - positions[0];
    let cross = d.cross_matrix();
    let (j0, j1) = (&jacobians[0], &jacobians[1]);
    let linear = j1.fixed_rows::<3>(0) - j0.fixed_rows::<3>(0) + cross * j0.fixed_rows::<3>(3);
    let angular = j1.fixed_rows::<3>(3) - j0.fixed_rows::<3>(3);
    out.jacobian.rows_mut(0, 3).copy_from(&linear);
    out.jacobian.rows_mut(3, 3).copy_from(&angular);
    let (e_p, e_r) = grasp.error_vectors(positions, rotations);
    out.velocity.rows_mut(0, 3).copy_from(&(e_p * k_x));
    out.velocity.rows_mut(3, 3).copy_from(&(e_r * k_x));
}

/// Two-sided bounds on task coordinates' velocities over the next control period:
/// `lower <= A nu <= upper`, row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskBox {
    /// The coordinates' Jacobian `A` (k x (6 + n)).
    pub jacobian: DMatrix<f64>,
    /// Smallest allowed velocity of each coordinate.
    pub lower: DVector<f64>,
    /// Largest allowed velocity of each coordinate.
    pub upper: DVector<f64>,
}

impl TaskBox {
    /// A box with no rows.
    pub fn empty() -> TaskBox {
        TaskBox {
            jacobian: DMatrix::zeros(0, 0),
            lower: DVector::zeros(0),
            upper: DVector::zeros(0),
        }
    }
}

/// The box of the hands' common pose, written into `out` (6 rows): the common point
/// `c = (p_0 + p_1) / 2` (Jacobian `J_c = (J_v,0 + J_v,1) / 2`) within `bound` of its start
/// along each world axis, and the common rotation `theta = (log(R_0 R_0,start^T) +
/// log(R_1 R_1,start^T)) / 2` (Jacobian `(J_w,0 + J_w,1) / 2`, exact to first order in
/// theta) within `rotation_bound` about each axis. The bounds are velocity dampers of gain
/// `k` (1/s): `k (x_0 - b - x) <= xdot <= k (x_0 + b - x)`, so a coordinate slows down as
/// it nears its bound and reaches it only asymptotically, and its speed stays below
/// `2 k b`; a coordinate outside its box is brought back at the same rate.
pub fn common_pose_box(
    jacobians: &[Matrix6xX<f64>],
    positions: &[Vector3<f64>],
    rotations: &[UnitQuaternion<f64>],
    grasp: &RelativeGrasp,
    k: f64,
    out: &mut TaskBox,
) {
    let dim = jacobians[0].ncols();
    if out.jacobian.shape() != (6, dim) {
        *out = TaskBox {
            jacobian: DMatrix::zeros(6, dim),
            lower: DVector::zeros(6),
            upper: DVector::zeros(6),
        };
    }
    let (j0, j1) = (&jacobians[0], &jacobians[1]);
    out.jacobian
        .rows_mut(0, 3)
        .copy_from(&((j0.fixed_rows::<3>(0) + j1.fixed_rows::<3>(0)) * 0.5));
    out.jacobian
        .rows_mut(3, 3)
        .copy_from(&((j0.fixed_rows::<3>(3) + j1.fixed_rows::<3>(3)) * 0.5));
    let c = 0.5 * (positions[0] + positions[1]);
    let theta = 0.5
        * ((rotations[0] * grasp.start_rotations[0].inverse()).scaled_axis()
            + (rotations[1] * grasp.start_rotations[1].inverse()).scaled_axis());
    for (row, offset, b) in [
        (0, grasp.common_start - c, grasp.bound),
        (3, -theta, grasp.rotation_bound),
    ] {
        let b = Vector3::repeat(b);
        out.lower.rows_mut(row, 3).copy_from(&((offset - b) * k));
        out.upper.rows_mut(row, 3).copy_from(&((offset + b) * k));
    }
}

/// A rigid load carried by the hands: its mass and its inertia about its centre, in its own
/// axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarriedLoad {
    /// Mass, kg.
    pub mass: f64,
    /// Inertia about the centre, load axes, kg m^2.
    pub inertia: Matrix3<f64>,
}

impl CarriedLoad {
    /// A uniform box of `mass` and full edge lengths `size`:
    /// `I = m / 12 diag(y^2 + z^2, x^2 + z^2, x^2 + y^2)`.
    pub fn uniform_box(mass: f64, size: [f64; 3]) -> CarriedLoad {
        let [x, y, z] = size.map(|v| v * v);
        CarriedLoad {
            mass,
            inertia: Matrix3::from_diagonal(&Vector3::new(y + z, x + z, x + y)) * (mass / 12.0),
        }
    }
}

/// The angular momentum about the robot's centre of mass `c` of the robot and a load welded
/// to hand 0, as rows over the generalized velocity, written into `out` (3 x (6 + n)):
///
/// `K nu = A_G,w nu + R_L I_L R_L^T J_w,0 nu + m_L (p_L - c) x J_L nu`,
/// `J_L = J_v,0 - [p_L - p_0]x J_w,0`
///
/// with `A_G,w` the angular rows of the robot's centroidal momentum matrix, `(p_L, R_L)` the
/// load's pose and `J_L` the Jacobian of its centre (a point of hand 0). Holding `K nu = 0`
/// (a balance row) makes the commanded motion carry no angular momentum, so the ground has
/// to supply no moment to keep the base from turning.
pub fn carried_angular_momentum(
    momentum_matrix: &Matrix6xX<f64>,
    hand: &Matrix6xX<f64>,
    hand_position: &Vector3<f64>,
    load_pose: &Isometry3<f64>,
    load: &CarriedLoad,
    com: &Vector3<f64>,
    out: &mut Matrix3xX<f64>,
) {
    let p_l = load_pose.translation.vector;
    let r = load_pose.rotation.to_rotation_matrix();
    let inertia = r * load.inertia * r.transpose();
    let jw = hand.fixed_rows::<3>(3);
    let jl = hand.fixed_rows::<3>(0) - (p_l - hand_position).cross_matrix() * jw;
    *out = momentum_matrix.fixed_rows::<3>(3)
        + inertia * jw
        + (p_l - com).cross_matrix() * jl * load.mass;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The point Jacobian of a point at `p` on a body moved by the twist `(v, w)` of the
    /// origin (the generalized velocity): `[I, -[p]x; 0, I]`.
    fn rigid(p: &Vector3<f64>) -> Matrix6xX<f64> {
        let mut j = Matrix6xX::zeros(6);
        j.fixed_view_mut::<3, 3>(0, 0).fill_with_identity();
        j.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-p.cross_matrix()));
        j.fixed_view_mut::<3, 3>(3, 3).fill_with_identity();
        j
    }

    #[test]
    fn a_rigid_motion_of_both_hands_leaves_the_relative_pose_alone() {
        let p = [Vector3::new(0.5, -0.2, 1.0), Vector3::new(0.45, 0.25, 1.05)];
        let r = [
            UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3),
            UnitQuaternion::from_euler_angles(-0.3, 0.1, 0.2),
        ];
        let grasp = RelativeGrasp::new(&p, &r, 0.05, 0.3);
        let jacobians = [rigid(&p[0]), rigid(&p[1])];
        let mut task = Task::new(DMatrix::zeros(0, 0), DVector::zeros(0));
        relative_pose_task(&jacobians, &p, &r, &grasp, 2.0, &mut task);
        assert!(task.jacobian.norm() < 1e-12, "{}", task.jacobian);
        assert!(task.velocity.norm() < 1e-12);
        // Hand 1 moved 1 cm along x: the desired velocity pulls it back at K_x.
        let moved = [p[0], p[1] + Vector3::new(0.01, 0.0, 0.0)];
        relative_pose_task(&jacobians, &moved, &r, &grasp, 2.0, &mut task);
        assert!((task.velocity[0] + 0.02).abs() < 1e-12);
        assert!((grasp.error(&moved, &r).0 - 0.01).abs() < 1e-12);
    }

    #[test]
    fn the_relative_pose_rows_are_the_rate_of_the_relative_pose() {
        // Hand 0 turns about z at 1 rad/s about the origin, hand 1 is still: hand 1 moves
        // in hand 0's frame at -w x d, and turns at -w.
        let p = [Vector3::new(1.0, 0.0, 0.0), Vector3::new(1.0, 0.5, 0.0)];
        let r = [UnitQuaternion::identity(); 2];
        let grasp = RelativeGrasp::new(&p, &r, 0.05, 0.3);
        let jacobians = [rigid(&p[0]), Matrix6xX::zeros(6)];
        let mut task = Task::new(DMatrix::zeros(0, 0), DVector::zeros(0));
        relative_pose_task(&jacobians, &p, &r, &grasp, 1.0, &mut task);
        let nu = DVector::from_vec(vec![0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
        let rate = &task.jacobian * nu;
        // Hand 0's own velocity: w x p_0 = (0, 1, 0); relative: -(0, 1, 0) - w x d = (0.5, -1, 0).
        let expected = [0.5, -1.0, 0.0, 0.0, 0.0, -1.0];
        for (a, b) in rate.iter().zip(expected) {
            assert!((a - b).abs() < 1e-12, "{rate}");
        }
    }

    #[test]
    fn the_box_is_a_velocity_damper_on_the_common_pose() {
        let p = [Vector3::new(0.0, -0.2, 1.0), Vector3::new(0.0, 0.2, 1.0)];
        let r = [UnitQuaternion::identity(); 2];
        let grasp = RelativeGrasp::new(&p, &r, 0.05, 0.3);
        let jacobians = [rigid(&p[0]), rigid(&p[1])];
        let mut b = TaskBox::empty();
        // The common point 3 cm along +x, turned 0.1 rad about z.
        let moved = [p[0] + Vector3::x() * 0.03, p[1] + Vector3::x() * 0.03];
        let turned = [UnitQuaternion::from_euler_angles(0.0, 0.0, 0.1); 2];
        common_pose_box(&jacobians, &moved, &turned, &grasp, 2.0, &mut b);
        assert!((b.upper[0] - 2.0 * 0.02).abs() < 1e-12);
        assert!((b.lower[0] + 2.0 * 0.08).abs() < 1e-12);
        assert!((b.upper[5] - 2.0 * 0.2).abs() < 1e-12);
        assert!((b.lower[5] + 2.0 * 0.4).abs() < 1e-12);
        // The common point's row: the mean of the hands' linear rows.
        assert_eq!(b.jacobian[(0, 0)], 1.0);
        assert!((b.jacobian[(0, 5)] - 0.0).abs() < 1e-12);
    }
}
