//! The tone curves a timeline can name (`output.tonemap`). What a curve
//! does to a value is `film`'s (`film::ToneMap`).

/// How exposed linear values are brought into [0, 1].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Curve {
    /// Clip to [0, 1]: exact below 1, every brighter value white.
    #[default]
    Clip,
    /// Identity up to the knee (`film::FILMIC_KNEE`), then a Reinhard-style shoulder
    /// k + (1 − k)·t/(1 + t), t = (x − k)/(1 − k): continuous with slope 1 at
    /// the knee, strictly increasing, below 1 for every finite x.
    Filmic,
}

impl Curve {
    /// Every curve, in the order of [`Curve::name`]s in the documentation.
    pub const ALL: [Curve; 2] = [Curve::Clip, Curve::Filmic];

    /// The timeline's name of the curve (`output.tonemap`).
    pub fn name(self) -> &'static str {
        match self {
            Curve::Clip => "clip",
            Curve::Filmic => "filmic",
        }
    }

    /// The curve called `name`.
    pub fn from_name(name: &str) -> Option<Curve> {
        Curve::ALL.into_iter().find(|c| c.name() == name)
    }
}
