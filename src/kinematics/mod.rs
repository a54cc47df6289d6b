//! The controller's own f64 kinematic model built from URDF: forward kinematics, Jacobians, centre of mass, joint-derivative and manipulability Jacobians (method.md section 3).
