//! How a run's start pose came about: the keyframe, how far it was raised onto the floor,
//! and whether it was replaced by a stand pose made from the model.

use std::fmt;

/// The start pose of a MuJoCo robot, as the run's start event reports it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StartPose {
    /// The keyframe the robot started from.
    pub keyframe: String,
    /// How far that keyframe was raised so that its lowest foot rests on the floor (m).
    pub lift: f64,
    /// Why the keyframe could not be stood on, when quadlab made a stand pose instead.
    pub replaced: Option<String>,
}

impl fmt::Display for StartPose {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "from keyframe `{}`", self.keyframe)?;
        if let Some(why) = &self.replaced {
            write!(f, " replaced by a stand pose made from the model ({why})")?;
        }
        if self.lift > 0.0 {
            write!(
                f,
                " raised {:.1} cm so that its lowest foot rests on the floor",
                self.lift * 100.0
            )?;
        }
        Ok(())
    }
}
