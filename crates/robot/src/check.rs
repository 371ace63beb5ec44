//! Argument checks shared by the algorithms: one comparison each, no allocation.

use crate::{Data, Model, RobotError};

/// Checks that `x` has one entry per degree of freedom and that `data` fits `model`.
#[inline]
pub(crate) fn dofs(
    model: &Model,
    data: &Data,
    what: &'static str,
    x: &[f64],
) -> Result<(), RobotError> {
    if x.len() != model.nv() {
        return Err(RobotError::Dimension {
            what,
            got: x.len(),
            expected: model.nv(),
        });
    }
    if !data.fits(model) {
        return Err(RobotError::Dimension {
            what: "data (built for another model, or frames added after Data::new)",
            got: data.kinematics.o_m_f.len(),
            expected: model.frames.len(),
        });
    }
    Ok(())
}

/// Checks a frame id.
#[inline]
pub(crate) fn frame(model: &Model, frame: usize) -> Result<(), RobotError> {
    if frame < model.frames.len() {
        Ok(())
    } else {
        Err(RobotError::UnknownFrame(format!("#{frame}")))
    }
}
