//! The Rapier world: the robot multibody, ground, load and props; stepping; state readout.
