//! Kinematic chains of driving-simulator motion systems (work in progress).
