//! Generates two chains into OUT_DIR/chains.rs: one from a TOML file, one
//! built in code.
use kinematics_gen::{ChainDef, DofLimits, Stage, Variant};

fn main() -> Result<(), kinematics_gen::Error> {
    kinematics_gen::Builder::new()
        .config("rail-hexapod.toml")
        .chain(robot_arm()?) // a chain built in code, below
        .variants(&[Variant::Exact, Variant::SmallAngle])
        .compile("chains.rs")?;
    Ok(())
}

/// A serial "robot arm" simulator: a 1 m riser, then two revolute joints
/// about non-coordinate axes carrying the cabin.
fn robot_arm() -> Result<ChainDef, kinematics_gen::Error> {
    Ok(ChainDef::builder("arm-sim")
        .stage(Stage::Offset {
            translation: [0.0, 0.0, 1.0],
            rotation: [0.0, 0.0, 0.0],
        })
        .stage(Stage::Revolute {
            name: "shoulder".into(),
            axis: [0.0, 0.6, 0.8],
        })
        .stage(Stage::Offset {
            translation: [0.8, 0.0, 0.0],
            rotation: [0.0, 0.0, 0.0],
        })
        .stage(Stage::Revolute {
            name: "wrist".into(),
            axis: [1.0, 0.0, 0.0],
        })
        .limits_all(DofLimits::symmetric(0.5, 0.8, 3.0))
        .crp_offset([0.0, 0.0, 0.5])
        .build()?)
}
